// Tests for report/html and the pictures of report/images: what the page shows, where its
// images are, compile errors in place, everything a student wrote escaped, and the heat map's
// colours. That the pages render in a real browser is tested in tests/e2e/browser/browser_test.cpp.
#include "report/html.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "report/images.h"
#include "report/markup.h"
#include "report/names.h"

namespace grader::report {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

Report wrong_specular() {
  Report r;
  r.task = "phong";
  r.submission = "alice";
  r.verdict = Verdict::fail;
  r.score = 6;
  r.max_score = 10;
  r.resolution = 128;
  for (const char* name : {"ambient", "diffuse", "specular"}) {
    TermReport t;
    t.term = *spec::parse_term(name);
    t.status = std::string(name) == "specular" ? TermStatus::wrong : TermStatus::ok;
    t.worst_scene = spec::SetupName{"sphere", "key"};
    r.terms.push_back(t);
  }
  r.scenes = {{{"sphere", "key"}, {spec::Term::specular}, "a rotated sphere; light: from the upper right"},
              {{"cube", "rim"}, {}, ""}};
  Finding f;
  f.term = spec::Term::specular;
  f.code = MistakeCode{"specular.reflect_or_view_sign"};
  f.agreement = 0.998;
  f.message = "r . v has the wrong sign.";
  f.hint = "Reflect the direction in which the light arrives, r = reflect(-l, n).";
  f.scene = spec::SetupName{"sphere", "key"};
  f.pixel = std::array<int, 2>{64, 32};
  f.expected = std::array<float, 3>{0.9f, 0.9f, 0.9f};
  f.actual = std::array<float, 3>{0.1f, 0.1f, 0.1f};
  r.findings.push_back(f);
  return r;
}

TEST(HtmlSubmission, VerdictAndScoreComeFirst) {
  const std::string html = submission_html(wrong_specular());
  const auto banner = html.find("<header class=\"banner\" data-verdict=\"fail\">");
  ASSERT_NE(banner, std::string::npos);
  EXPECT_LT(html.find("Not yet: 1 term differs from the reference"), html.find("id=\"terms\""));
  EXPECT_NE(html.find("Score 6.0 of 10"), std::string::npos);
  EXPECT_LT(banner, html.find("id=\"findings\""));
}

TEST(HtmlSubmission, APassGetsTheGreenBanner) {
  Report r = wrong_specular();
  r.verdict = Verdict::pass;
  r.findings.clear();
  for (TermReport& t : r.terms) t.status = TermStatus::ok;
  const std::string html = submission_html(r);
  EXPECT_NE(html.find("<header class=\"banner pass\""), std::string::npos);
  EXPECT_NE(html.find("Passed: every term matches the reference"), std::string::npos);
  EXPECT_EQ(html.find("id=\"findings\""), std::string::npos);
}

TEST(HtmlSubmission, AWrongTermShowsItsWordsAndTheScenesWhereItShowsMost) {
  Report r = wrong_specular();
  r.imaged_setups = {{"sphere", "key"}};
  const std::string html = submission_html(r);
  EXPECT_NE(html.find("Specular is wrong"), std::string::npos);
  EXPECT_NE(html.find("r . v has the wrong sign."), std::string::npos);
  EXPECT_NE(html.find("<p class=\"hint\">Reflect the direction"), std::string::npos);
  EXPECT_NE(html.find("A known mistake (<code>specular.reflect_or_view_sign</code>)"), std::string::npos);
  EXPECT_NE(html.find("on at least 99.8% of the pixels of every scene"), std::string::npos);
  // The whole picture and the term alone, each with the swap control, reference, yours and
  // the heat map; the finding's pixel ringed on each.
  for (const char* pass : {"full", "specular"}) {
    SCOPED_TRACE(pass);
    for (const char* kind : {"reference", "submission", "difference"})
      EXPECT_NE(html.find("src=\"sphere-key/" + std::string(pass) + "_" + kind + ".png\""),
                std::string::npos);
    // Its pixels read out under the pointer, from the script written beside the pictures.
    // The keyboard's cursor starts on the ringed pixel.
    EXPECT_NE(html.find("<div class=\"row\" data-pass=\"" + std::string(pass) +
                        "\" data-pixels=\"sphere-key/" + pass + "\" data-x=\"64\" data-y=\"32\">"),
              std::string::npos);
    EXPECT_NE(html.find("<script src=\"sphere-key/" + std::string(pass) + "_pixels.js\"></script>"),
              std::string::npos);
  }
  // Every picture says what it is: which of the three, the pass and the setup.
  EXPECT_NE(html.find("alt=\"The reference: The specular term alone, scene sphere under light key\""),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("alt=\"Where yours differs from the reference (the heat map): The specular term alone, "
                      "scene sphere under light key\""),
            std::string::npos);
  EXPECT_NE(html.find("href=\"sphere-key/specular_tolerance.png\""), std::string::npos);
  // The swap is a checkbox the style sheet follows (it works without JavaScript); no button
  // in the page does nothing without it.
  EXPECT_GE(count(html, "<input type=\"checkbox\" class=\"swap\">"), 2u);
  EXPECT_EQ(count(html, "<button"), 0u);
  // Each readout has an id of its own (the pictures name it) and says it needs JavaScript.
  EXPECT_NE(html.find("<p class=\"readout\" id=\"readout-1\" aria-live=\"polite\">The pixel readout needs "
                      "JavaScript"),
            std::string::npos);
  EXPECT_NE(html.find("id=\"readout-2\""), std::string::npos);
  EXPECT_NE(html.find("left:50.39%;top:25.39%"), std::string::npos);  // pixel (64, 32) of 128
  EXPECT_NE(html.find("the reference is (0.900, 0.900, 0.900) and yours (0.100, 0.100, 0.100)"),
            std::string::npos);
  EXPECT_NE(html.find("id=\"legend\""), std::string::npos);
}

TEST(HtmlSubmission, OnlyImagesThatWereWrittenAreShown) {
  const std::string html = submission_html(wrong_specular());  // no imaged setups
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("r . v has the wrong sign."), std::string::npos);
  EXPECT_NE(html.find("shows most in scene sphere under light key"), std::string::npos);
}

TEST(HtmlSubmission, AMistakeOnSeveralTermsIsOneArticle) {
  Report r = wrong_specular();
  Finding second = r.findings.front();
  second.term = spec::Term::diffuse;
  r.findings.push_back(second);
  const std::string html = submission_html(r);
  EXPECT_EQ(count(html, "<article class=\"finding\""), 1u);
  EXPECT_NE(html.find("Specular and diffuse are wrong"), std::string::npos);
}

TEST(HtmlSubmission, CompileErrorsAreShownInTheSourceWithTheLineMarked) {
  Report r;
  r.task = "phong";
  r.verdict = Verdict::compile_error;
  std::string text;
  for (int line = 1; line <= 12; ++line)
    text += line == 4 ? "\tgl_position = p;\n" : "// line " + std::to_string(line) + "\n";
  r.sources.push_back({"phong_vert.glsl", text});
  r.sources.push_back({"phong_frag.glsl", "void main() {}\n"});
  Diagnostic d;
  d.where.file = "phong_vert.glsl";
  d.where.line = 4;
  d.where.column = 2;  // the token after the tab
  d.message = "'gl_position': undeclared identifier";
  r.diagnostics.push_back(d);
  Diagnostic missing;
  missing.where.file = "phong_frag.glsl";
  missing.message = "no main";
  r.diagnostics.push_back(missing);
  const std::string html = submission_html(r);
  EXPECT_NE(html.find("Your shaders do not compile yet"), std::string::npos);
  EXPECT_NE(
      html.find("<tr class=\"marked\" data-line=\"4\"><td class=\"ln\">4</td><td>    gl_position = p;</td>"),
      std::string::npos)
      << html;
  // The caret under the column, past the tab expanded to four spaces.
  EXPECT_NE(html.find("<td>    ^ error: &#39;gl_position&#39;: undeclared identifier</td>"),
            std::string::npos);
  // Two lines of context each side, no more.
  EXPECT_NE(html.find("data-line=\"2\""), std::string::npos);
  EXPECT_NE(html.find("data-line=\"6\""), std::string::npos);
  EXPECT_EQ(html.find("data-line=\"1\""), std::string::npos);
  EXPECT_EQ(html.find("data-line=\"7\""), std::string::npos);
  // A message with no line is listed, not placed; the other file is not listed at all.
  EXPECT_NE(html.find("<code>phong_frag.glsl</code>: error: no main"), std::string::npos);
  EXPECT_EQ(html.find("data-file=\"phong_frag.glsl\""), std::string::npos);
}

TEST(HtmlSubmission, EverythingAStudentWroteIsEscaped) {
  Report r = wrong_specular();
  r.submission = "<script>alert(1)</script>";
  r.sources.push_back({"phong_frag.glsl", "x</script><img src=x onerror=alert(2)>\n"});
  Diagnostic d;
  d.where.file = "phong_frag.glsl";
  d.where.line = 1;
  d.message = "unexpected '<'";
  r.diagnostics.push_back(d);
  const std::string html = submission_html(r);
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("x&lt;/script&gt;&lt;img src=x onerror=alert(2)&gt;"), std::string::npos);
  EXPECT_EQ(count(html, "<script>"), 1u);  // the page's own
}

TEST(HtmlIndex, LinksEveryStudentSortablyWithTheClassMistakesInWords) {
  spec::Task task;
  task.name = "phong";
  task.title = "Phong lighting";
  spec::Mistake mistake;
  mistake.code = "diffuse.not_clamped";
  mistake.message = "n.l is not clamped.";
  task.mistakes.push_back(mistake);
  const std::vector<StudentRow> rows = {
      {"<b>ob & chloé", Verdict::fail, 6, 10, {spec::Term::diffuse}, {MistakeCode{"diffuse.not_clamped"}}, true, ""},
      {"alice", Verdict::pass, 10, 10, {}, {}, true, ""},
      {"dan", Verdict::compile_error, 0, 10, {}, {}, true, "phong.frag:12:3: 'normalise' : no matching <overload>"},
      {"erin", Verdict::fail, 8, 10, {spec::Term::ambient},
       {TermFaultCode{spec::Term::ambient, TermFault::wrong}, Rule::light_uncontrolled}, true, ""},
  };
  const std::string html = class_index_html(task, rows);
  EXPECT_NE(html.find("4 students"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"%3Cb%3Eob%20%26%20chlo%C3%A9/report.html\">&lt;b&gt;ob &amp; chloé</a>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<a href=\"alice/report.html\">alice</a>"), std::string::npos);
  EXPECT_EQ(html.find("<b>ob"), std::string::npos);
  // Sort keys: verdicts in the order of docs/report.md section 3, scores as numbers.
  EXPECT_NE(html.find("data-value=\"0-pass\""), std::string::npos);
  EXPECT_NE(html.find("data-value=\"3-compile_error\""), std::string::npos);
  EXPECT_NE(html.find("data-value=\"6.0000\""), std::string::npos);
  EXPECT_NE(html.find("<th data-key=\"score\" data-type=\"number\">Score</th>"), std::string::npos);
  // The headers become buttons by the script only; without it a line says sorting needs it.
  EXPECT_EQ(count(html, "<button"), 0u);
  EXPECT_NE(html.find("<noscript><p class=\"needs-script\">Sorting the table by a column needs JavaScript"),
            std::string::npos);
  // A student whose shaders were not judged: another colour than a fail, and the first message
  // with its file and line.
  EXPECT_NE(html.find("class=\"status-error\">compile_error</td>"), std::string::npos);
  EXPECT_NE(html.find("<span class=\"problem\">phong.frag:12:3: &#39;normalise&#39; : no matching &lt;overload&gt;</span>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("class=\"status-wrong\">fail</td>"), std::string::npos);
  // The class's mistakes in the library's words.
  EXPECT_NE(html.find("<td>n.l is not clamped.</td><td><code>diffuse.not_clamped</code>"), std::string::npos);
  // A finding no library mistake explains: a sentence, not its code again.
  EXPECT_NE(
      html.find("<td>The ambient term differs from the expected one.</td><td><code>ambient.wrong</code>"),
      std::string::npos)
      << html;
  EXPECT_NE(html.find("<td>Light shows that no uniform controls: a constant colour is added.</td>"),
            std::string::npos);
  // The bar's length is the share of the class on a track of the whole class.
  EXPECT_NE(html.find("<span class=\"bar\" style=\"width:25.0%\">"), std::string::npos);
}

// Every code the grader's own rules can give has a sentence for people, other than the code.
TEST(CodeSentence, EveryTermFaultAndEveryRuleHasOne) {
  for (int r = 0; r <= static_cast<int>(Rule::interface_too_many_varyings); ++r) {
    const std::string code = rule_name(static_cast<Rule>(r));
    SCOPED_TRACE(code);
    EXPECT_GT(code_sentence(static_cast<Rule>(r)).size(), 20u);
    EXPECT_EQ(parse_code(code), FindingCode{static_cast<Rule>(r)});
  }
  for (spec::Term term :
       {spec::Term::ambient, spec::Term::diffuse, spec::Term::specular, spec::Term::emission})
    for (int f = 0; f <= static_cast<int>(TermFault::misplaced); ++f) {
      const FindingCode typed = TermFaultCode{term, static_cast<TermFault>(f)};
      const std::string code = code_name(typed);
      SCOPED_TRACE(code);
      EXPECT_GT(code_sentence(typed).size(), 20u);
      EXPECT_EQ(code_sentence(typed).find(code), std::string::npos);
      EXPECT_EQ(parse_code(code), typed);
    }
  // A library mistake's: its task has the words.
  EXPECT_EQ(parse_code("diffuse.not_clamped"), FindingCode{MistakeCode{"diffuse.not_clamped"}});
  EXPECT_EQ(code_sentence(parse_code("diffuse.not_clamped")), "");
  EXPECT_EQ(code_sentence(parse_code("nonsense")), "");
}

// A setup's label read back: the scene, then the light; words that are not a label are none.
TEST(SetupLabel, IsReadBackAsTheSceneAndTheLight) {
  EXPECT_EQ(parse_setup_label("sphere/key"), (spec::SetupName{"sphere", "key"}));
  EXPECT_EQ(parse_setup_label(spec::setup_label({"torus", "spot-low"})), (spec::SetupName{"torus", "spot-low"}));
  EXPECT_EQ(parse_setup_label("sphere"), std::nullopt);
  EXPECT_EQ(parse_setup_label("/key"), std::nullopt);
  EXPECT_EQ(parse_setup_label("sphere/"), std::nullopt);
}

TEST(Markup, UrlSegmentsKeepOnlyUnreservedBytes) {
  EXPECT_EQ(url_segment("a-b_c.d~e"), "a-b_c.d~e");
  EXPECT_EQ(url_segment("a b/c?d#e"), "a%20b%2Fc%3Fd%23e");
  EXPECT_EQ(escape_markup("a<b>&\"'\x01"), "a&lt;b&gt;&amp;&quot;&#39; ");
}

TEST(HeatMap, ColoursSayWhichWayAndHowFarAPixelIsOff) {
  Image reference(6, 1), submission(6, 1);
  for (int x = 0; x < 5; ++x) reference.covered[static_cast<std::size_t>(x)] = 1;
  for (int x = 0; x < 4; ++x) submission.covered[static_cast<std::size_t>(x)] = 1;
  for (int c = 0; c < 3; ++c) reference.rgba[static_cast<std::size_t>(c)] = 1.0f;  // white where it matched
  const std::vector<float> excess = {0.0f, 16.0f, -1.0001f, std::numeric_limits<float>::quiet_NaN(),
                                     0.0f, 0.0f};
  const std::vector<float> rgb = difference_heat_map(reference, submission, excess);
  ASSERT_EQ(rgb.size(), 18u);
  auto pixel = [&](int x) { return std::array<float, 3>{rgb[x * 3], rgb[x * 3 + 1], rgb[x * 3 + 2]}; };
  EXPECT_NEAR(pixel(0)[0], 0.5f, 1e-5f);  // grey: the reference, dimmed
  EXPECT_EQ(pixel(0)[0], pixel(0)[2]);
  EXPECT_GT(pixel(1)[0], 0.7f);  // far brighter: deep red
  EXPECT_LT(pixel(1)[1], 0.05f);
  EXPECT_GT(pixel(2)[2], 0.9f);  // just darker: light blue
  EXPECT_GT(pixel(2)[1], 0.7f);
  EXPECT_EQ(pixel(3), kHeatNonFinite);  // NaN: white
  EXPECT_EQ(pixel(4), kHeatMisplaced);  // covered by one only: purple
  EXPECT_LT(pixel(5)[0], 0.1f);         // nothing there
}

// Machado, Oliveira and Fernandes (2009), severity 1: what a viewer with protanopia or
// deuteranopia sees of a colour (in linear RGB; the colours are sRGB).
Rgb seen_with(const float (&m)[3][3], const Rgb& srgb) {
  auto to_linear = [](float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); };
  auto to_srgb = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  };
  const Rgb linear{to_linear(srgb[0]), to_linear(srgb[1]), to_linear(srgb[2])};
  Rgb out{};
  for (int i = 0; i < 3; ++i)
    out[i] = to_srgb(m[i][0] * linear[0] + m[i][1] * linear[1] + m[i][2] * linear[2]);
  return out;
}

// Every colour of the key stays distinct from every other for normal vision, protanopia and
// deuteranopia: no two closer than 0.3 (of the 1.73 between black and white) in sRGB.
TEST(HeatMap, TheKeysColoursStayDistinctUnderProtanopiaAndDeuteranopia) {
  static const float kIdentity[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  static const float kProtanopia[3][3] = {{0.152286f, 1.052583f, -0.204868f},
                                          {0.114503f, 0.786281f, 0.099216f},
                                          {-0.003882f, -0.048116f, 1.051998f}};
  static const float kDeuteranopia[3][3] = {{0.367322f, 0.860646f, -0.227968f},
                                            {0.280085f, 0.672501f, 0.047413f},
                                            {-0.011820f, 0.042940f, 0.968881f}};
  const std::vector<std::pair<const char*, Rgb>> key = {
      {"empty", kHeatEmpty},          {"match", kHeatMatchLight},
      {"brighter", kHeatBrighter},    {"much brighter", kHeatMuchBrighter},
      {"darker", kHeatDarker},        {"much darker", kHeatMuchDarker},
      {"non-finite", kHeatNonFinite}, {"misplaced", kHeatMisplaced}};
  for (const auto& [vision, matrix] : {std::pair{"normal", &kIdentity}, std::pair{"protanopia", &kProtanopia},
                                       std::pair{"deuteranopia", &kDeuteranopia}})
    for (std::size_t a = 0; a < key.size(); ++a)
      for (std::size_t b = a + 1; b < key.size(); ++b) {
        const Rgb x = seen_with(*matrix, key[a].second), y = seen_with(*matrix, key[b].second);
        const float d = std::sqrt((x[0] - y[0]) * (x[0] - y[0]) + (x[1] - y[1]) * (x[1] - y[1]) +
                                  (x[2] - y[2]) * (x[2] - y[2]));
        EXPECT_GE(d, 0.3f) << vision << ": " << key[a].first << " and " << key[b].first;
      }
  // The colours the old key had for NaN (green) and coverage (yellow) merge under protanopia:
  // the test tells them apart from distinct ones.
  const Rgb green = seen_with(kProtanopia, {0.2f, 1.0f, 0.2f}),
            yellow = seen_with(kProtanopia, {1.0f, 0.85f, 0.0f});
  EXPECT_LT(std::abs(green[0] - yellow[0]) + std::abs(green[1] - yellow[1]) + std::abs(green[2] - yellow[2]),
            0.3f);
}

TEST(HeatMap, TolerancePictureRunsFromTheTightestToOpen) {
  const std::vector<float> rgb = tolerance_picture({0.0118f, 0.0118f + 0.0625f, 0.0118f + 0.25f, 2.0f});
  EXPECT_FLOAT_EQ(rgb[0], 0.0f);
  EXPECT_NEAR(rgb[3], 0.5f, 1e-5f);
  EXPECT_FLOAT_EQ(rgb[6], 1.0f);
  EXPECT_FLOAT_EQ(rgb[9], 1.0f);
}

TEST(ImagePaths, NameTheSetupFolderAndThePass) {
  EXPECT_EQ(image_path(spec::SetupName{"sphere", "key"}, "specular", "difference"),
            "sphere-key/specular_difference.png");
  EXPECT_EQ(image_path(spec::SetupName{"sphere", "key"}, "ambient+diffuse", "reference", "exr"),
            "sphere-key/ambient-diffuse_reference.exr");
}

}  // namespace
}  // namespace grader::report
