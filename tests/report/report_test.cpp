// Tests for report/json and report/text: the contract's JSON fields, NaN kept valid, and the
// terminal summary.
#include <cstdio>
#include <unistd.h>
#include <fstream>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "grader/grader.h"
#include "report/html.h"
#include "report/json.h"
#include "report/markup.h"
#include "report/text.h"

namespace grader::report {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

Report sample_report() {
  Report r;
  r.task = "phong";
  r.submission = "submissions/alice";
  r.verdict = Verdict::fail;
  r.score = 7.5;
  r.max_score = 10;
  r.renderer = "llvmpipe";
  r.resolution = 128;
  r.renders = 42;
  r.seconds = 1.23456;

  TermReport ambient;
  ambient.term = spec::Term::ambient;
  ambient.status = TermStatus::ok;
  ambient.weight = 2;
  ambient.setups_judged = 5;
  ambient.tolerance = 0.0118f;
  ambient.max_fail_fraction = 0.01f;
  TermReport diffuse;
  diffuse.term = spec::Term::diffuse;
  diffuse.status = TermStatus::wrong;
  diffuse.weight = 4;
  diffuse.setups_judged = 5;
  diffuse.setups_wrong = 2;
  diffuse.worst_scene = spec::SetupName{"sphere", "back"};
  diffuse.fail_fraction = 0.25;
  diffuse.worst_excess = 0.3f;
  diffuse.tolerance = 0.0118f;
  TermReport specular;
  specular.term = spec::Term::specular;
  specular.status = TermStatus::untested;
  specular.weight = 4;
  r.terms = {ambient, diffuse, specular};

  Finding f;
  f.severity = Severity::error;
  f.term = spec::Term::diffuse;
  f.code = TermFaultCode{spec::Term::diffuse, TermFault::negative};
  f.message = "Your diffuse light goes below zero.";
  f.hint = "Clamp the cosine: max(dot(n, l), 0.0).";
  f.scene = spec::SetupName{"sphere", "back"};
  f.pixel = std::array<int, 2>{12, 40};
  f.expected = std::array<float, 3>{0.1f, 0.0f, 0.0f};
  f.actual = std::array<float, 3>{-0.3f, 0.0f, 0.0f};
  Finding warning;
  warning.severity = Severity::warning;
  warning.code = Rule::interface_unknown_uniform;
  warning.message = "The uniform 'uColour' is not one the grader sets.";
  warning.hint = "Use the framework's uniforms.";
  r.findings = {f, warning};

  Diagnostic d;
  d.stage = "fragment";
  d.where.file = "phong_frag.glsl";
  d.where.line = 12;
  d.where.column = 5;
  d.severity = Severity::error;
  d.message = "'colour' : undeclared identifier";
  d.source = "glslang";
  r.diagnostics = {d};
  return r;
}

TEST(ReportJson, TermStatusesAreSpelledAsTheReportFormatSays) {
  EXPECT_STREQ(term_status_name(TermStatus::ok), "ok");
  EXPECT_STREQ(term_status_name(TermStatus::wrong), "wrong");
  EXPECT_STREQ(term_status_name(TermStatus::untested), "untested");
}

TEST(ReportJson, ContractFields) {
  const nlohmann::json j = to_json(sample_report());
  EXPECT_EQ(j.at("task"), "phong");
  EXPECT_EQ(j.at("verdict"), "fail");
  EXPECT_DOUBLE_EQ(j.at("score").get<double>(), 7.5);
  EXPECT_DOUBLE_EQ(j.at("max_score").get<double>(), 10.0);

  const nlohmann::json& terms = j.at("terms");
  ASSERT_TRUE(terms.is_object());
  EXPECT_EQ(terms.size(), 3u);
  EXPECT_EQ(terms.at("ambient").at("status"), "ok");
  EXPECT_EQ(terms.at("diffuse").at("status"), "wrong");
  EXPECT_EQ(terms.at("specular").at("status"), "untested");
  EXPECT_EQ(terms.at("diffuse").at("worst_scene"), "sphere/back");

  const nlohmann::json& findings = j.at("findings");
  ASSERT_TRUE(findings.is_array());
  ASSERT_EQ(findings.size(), 2u);
  const nlohmann::json& f = findings[0];
  EXPECT_EQ(f.at("severity"), "error");
  EXPECT_EQ(f.at("term"), "diffuse");
  EXPECT_EQ(f.at("code"), "diffuse.negative");
  EXPECT_EQ(f.at("message"), "Your diffuse light goes below zero.");
  EXPECT_EQ(f.at("hint"), "Clamp the cosine: max(dot(n, l), 0.0).");
  EXPECT_EQ(f.at("scene"), "sphere/back");
  EXPECT_EQ(f.at("pixel"), nlohmann::json::array({12, 40}));
  ASSERT_EQ(f.at("expected").size(), 3u);
  EXPECT_NEAR(f.at("expected")[0].get<double>(), 0.1, 1e-5);
  EXPECT_NEAR(f.at("expected")[1].get<double>(), 0.0, 1e-9);
  ASSERT_EQ(f.at("actual").size(), 3u);
  EXPECT_NEAR(f.at("actual")[0].get<double>(), -0.3, 1e-5);

  const nlohmann::json& w = findings[1];
  EXPECT_EQ(w.at("severity"), "warning");
  EXPECT_TRUE(w.at("term").is_null()) << "no single term is to blame";
  EXPECT_EQ(w.at("code"), "interface.unknown_uniform");
  EXPECT_FALSE(w.contains("pixel"));
  EXPECT_FALSE(w.contains("expected"));
  EXPECT_FALSE(w.contains("actual"));
  EXPECT_FALSE(w.contains("scene"));

  const nlohmann::json& diagnostics = j.at("diagnostics");
  ASSERT_EQ(diagnostics.size(), 1u);
  const nlohmann::json& d = diagnostics[0];
  EXPECT_EQ(d.at("stage"), "fragment");
  EXPECT_EQ(d.at("file"), "phong_frag.glsl");
  EXPECT_EQ(d.at("line"), 12);
  EXPECT_EQ(d.at("column"), 5);
  EXPECT_EQ(d.at("severity"), "error");
  EXPECT_EQ(d.at("message"), "'colour' : undeclared identifier");
}

// The scale a wrong term is scored by, and what each term earns of its weight (report/score.h).
TEST(ReportJson, TheCreditRuleAndEachTermsCredit) {
  Report r = sample_report();
  const nlohmann::json plain = to_json(r);
  EXPECT_EQ(plain.at("credit"), nlohmann::json({{"rule", "all_or_nothing"}}));
  EXPECT_EQ(plain.at("terms").at("ambient").at("credit"), 1.0);
  EXPECT_EQ(plain.at("terms").at("diffuse").at("credit"), 0.0);
  EXPECT_EQ(plain.at("terms").at("specular").at("credit"), 0.0);
  r.score_rule.credit = spec::Credit::partial;
  r.score_rule.widely = 0.5;
  // Off in two of five setups: 0.1 of its pixels 0.25 off for its size loses 0.2 * 0.5 there, NaN
  // loses everything.
  for (int i = 0; i < 5; ++i) r.terms[1].setups.push_back({{"s" + std::to_string(i), "key"}});
  r.terms[1].setups[1] = {{"s1", "key"}, true, false, 0.1, 0.25};
  r.terms[1].setups[3] = {{"s3", "key"}, true, true, 0.01, 0.0};
  const nlohmann::json partial = to_json(r);
  EXPECT_EQ(partial.at("credit"),
            nlohmann::json({{"rule", "partial"}, {"widely", 0.5}, {"far", 0.5}, {"most", 0.9}}));
  EXPECT_DOUBLE_EQ(partial.at("terms").at("diffuse").at("credit").get<double>(), 0.78);  // 1 - 1.1 / 5
  EXPECT_EQ(partial.at("terms").at("specular").at("credit"), 0.0);                       // untested
}

// For disputes: the version and the command that grades the same files again, quoted for a shell.
TEST(ReportJson, SaysWhichGraderWroteItAndHowToGradeAgain) {
  Report r;
  r.task = "phong";
  r.submission = "class/alice";
  const nlohmann::json j = to_json(r);
  EXPECT_FALSE(j["grader_version"].get<std::string>().empty());
  EXPECT_EQ(j["reproduce"], "grader check phong class/alice");
  r.submission = "my shaders/it's";
  EXPECT_EQ(reproduce_command(r), "grader check phong 'my shaders/it'\\''s'");
  r.submission = "a/v.glsl b/f.glsl";
  r.submission_files = {"a/v.glsl", "b/f.glsl"};
  EXPECT_EQ(reproduce_command(r), "grader check phong --vert a/v.glsl --frag b/f.glsl");
}

// A folder whose name is not UTF-8, or holds control characters, is spelled with $'\xHH' so the
// shell gets its bytes back (the report's UTF-8 would have turned them into U+FFFD), and the
// report stays valid UTF-8.
TEST(ReportJson, TheReproduceCommandGivesTheShellANonUtf8NameBack) {
  Report r;
  r.task = "phong";
  r.submission = "class/x\xff it's\x1b";
  const std::string command = reproduce_command(r);
  EXPECT_EQ(command, "grader check phong $'class/x\\xFF it\\'s\\x1B'");
  EXPECT_EQ(valid_utf8(command), command);
  // bash reads it back to the very bytes.
  const std::string word = command.substr(std::string("grader check phong ").size());
  const std::string script = ::testing::TempDir() + "reproduce-" + std::to_string(::getpid()) + ".sh";
  std::ofstream(script) << "printf %s " << word << "\n";
  FILE* shell = ::popen(("bash " + script).c_str(), "r");
  ASSERT_NE(shell, nullptr);
  std::string back;
  char buffer[256];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, shell)) > 0;) back.append(buffer, n);
  ::pclose(shell);
  std::remove(script.c_str());
  EXPECT_EQ(back, r.submission);
  r.submission = "chlo\xc3\xa9 martin";  // valid UTF-8 with a space: plain quoting as before
  EXPECT_EQ(reproduce_command(r), "grader check phong 'chlo\xc3\xa9 martin'");
}

TEST(ReportJson, EveryVerdictName) {
  Report r = sample_report();
  const struct {
    Verdict verdict;
    const char* name;
  } cases[] = {{Verdict::pass, "pass"},
               {Verdict::fail, "fail"},
               {Verdict::compile_error, "compile_error"},
               {Verdict::link_error, "link_error"},
               {Verdict::interface_error, "interface_error"},
               {Verdict::timeout, "timeout"},
               {Verdict::crash, "crash"}};
  for (const auto& c : cases) {
    r.verdict = c.verdict;
    EXPECT_EQ(to_json(r).at("verdict"), c.name);
  }
}

TEST(ReportJson, EmptyReportHasEmptyCollections) {
  Report r;
  r.task = "ambient";
  r.verdict = Verdict::compile_error;
  const nlohmann::json j = to_json(r);
  EXPECT_TRUE(j.at("terms").is_object());
  EXPECT_TRUE(j.at("terms").empty());
  EXPECT_TRUE(j.at("findings").is_array());
  EXPECT_TRUE(j.at("findings").empty());
  EXPECT_TRUE(j.at("diagnostics").is_array());
  EXPECT_EQ(j.at("verdict"), "compile_error");
}

TEST(ReportJson, NanComesOutAsAStringAndTheJsonStaysValid) {
  Report r = sample_report();
  r.findings[0].actual = std::array<float, 3>{kNaN, 0.5f, std::numeric_limits<float>::infinity()};
  r.findings[0].expected = std::array<float, 3>{0.1f, -std::numeric_limits<float>::infinity(), 0.0f};
  r.terms[1].worst_excess = kNaN;
  const std::string text = to_json(r).dump(2);
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;

  const nlohmann::json back = nlohmann::json::parse(text);  // throws when invalid
  const nlohmann::json& actual = back.at("findings")[0].at("actual");
  EXPECT_EQ(actual[0], "NaN");
  EXPECT_NEAR(actual[1].get<double>(), 0.5, 1e-9);
  EXPECT_EQ(actual[2], "Inf");
  EXPECT_EQ(back.at("findings")[0].at("expected")[1], "-Inf");
  EXPECT_EQ(back.at("terms").at("diffuse").at("worst_excess"), "NaN");
  EXPECT_EQ(back.at("task"), "phong");
}

TEST(ReportJson, DumpParsesBackToTheSameDocument) {
  const nlohmann::json j = to_json(sample_report());
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

TEST(ReportText, DiagnosticsAsFileLineColumn) {
  const std::string text = summary(sample_report(), false);
  EXPECT_NE(text.find("phong_frag.glsl:12:5: error: 'colour' : undeclared identifier\n"), std::string::npos)
      << text;
  EXPECT_EQ(text.rfind("phong_frag.glsl:12:5: error: ", 0), 0u) << "diagnostics come first: " << text;
}

TEST(ReportText, DiagnosticWithoutColumnOrFile) {
  Report r = sample_report();
  r.diagnostics[0].where.column = 0;
  r.diagnostics[0].severity = Severity::warning;
  Diagnostic link;
  link.stage = "link";
  link.message = "missing output";
  r.diagnostics.push_back(link);
  const std::string text = summary(r, false);
  EXPECT_NE(text.find("phong_frag.glsl:12: warning: "), std::string::npos) << text;
  EXPECT_EQ(text.find("phong_frag.glsl:12:0"), std::string::npos) << text;
  EXPECT_NE(text.find("<link>: error: missing output\n"), std::string::npos) << text;
}

TEST(ReportText, NoAnsiEscapesWithoutColour) {
  const std::string text = summary(sample_report(), false);
  EXPECT_EQ(text.find('\033'), std::string::npos) << text;
  // The rest of the summary: verdict, score, terms, findings with hints and the pixel.
  EXPECT_NE(text.find("phong: fail"), std::string::npos) << text;
  EXPECT_NE(text.find("7.5 / 10"), std::string::npos) << text;
  EXPECT_NE(text.find("diffuse"), std::string::npos) << text;
  EXPECT_NE(text.find("wrong"), std::string::npos) << text;
  EXPECT_NE(text.find("[diffuse.negative]"), std::string::npos) << text;
  EXPECT_NE(text.find("Clamp the cosine"), std::string::npos) << text;
  EXPECT_NE(text.find("(12, 40)"), std::string::npos) << text;
  EXPECT_NE(text.find("-0.300"), std::string::npos) << text;
}

// Under partial credit, a wrong term says what it still earns, and why; under all or nothing,
// nothing is added.
TEST(ReportText, AWrongTermSaysWhatItEarnsUnderPartialCredit) {
  Report r = sample_report();
  for (int i = 0; i < 5; ++i) r.terms[1].setups.push_back({{"s" + std::to_string(i), "key"}});
  r.terms[1].setups[2] = {{"s2", "key"}, true, false, 0.037, 0.1};
  r.terms[1].setups_wrong = 1;
  EXPECT_EQ(summary(r, false).find("earns"), std::string::npos);
  r.score_rule.credit = spec::Credit::partial;
  const std::string text = summary(r, false);
  EXPECT_NE(
      text.find(
          "  diffuse   wrong  (earns 0.90 of its weight: off on 3.7% of its pixels in 1 of 5 setups)\n"),
      std::string::npos)
      << text;
  EXPECT_NE(text.find("  ambient   ok\n"), std::string::npos) << text;
  EXPECT_NE(text.find("  specular  untested\n"), std::string::npos) << text;
}

// The HTML report says it too, beside the term, and only under partial credit.
TEST(ReportHtml, AWrongTermSaysWhatItEarnsUnderPartialCredit) {
  Report r = sample_report();
  for (int i = 0; i < 5; ++i) r.terms[1].setups.push_back({{"s" + std::to_string(i), "key"}});
  r.terms[1].setups[2] = {{"s2", "key"}, true, false, 0.037, 0.1};
  r.terms[1].setups_wrong = 1;
  EXPECT_EQ(submission_html(r).find("class=\"credit\""), std::string::npos);
  r.score_rule.credit = spec::Credit::partial;
  const std::string html = submission_html(r);
  EXPECT_NE(html.find("<span class=\"credit\">(earns 0.90 of its weight: off on 3.7% of its pixels in 1 of 5 "
                      "setups)</span>"),
            std::string::npos)
      << html;
}

TEST(ReportText, ColourAddsAnsiEscapes) {
  const std::string coloured = summary(sample_report(), true);
  EXPECT_NE(coloured.find("\033["), std::string::npos);
  EXPECT_NE(coloured.find("\033[0m"), std::string::npos);
}

TEST(ReportText, NanPixelValuesDoNotBreakTheSummary) {
  Report r = sample_report();
  r.findings[0].actual = std::array<float, 3>{kNaN, 0.0f, 0.0f};
  const std::string text = summary(r, false);
  EXPECT_NE(text.find("[diffuse.negative]"), std::string::npos) << text;
  EXPECT_NE(text.find("nan"), std::string::npos) << text;
}

TEST(ReportText, AMistakeOnSeveralTermsIsPrintedOnceWithEachTermsPixel) {
  Report r = sample_report();
  Finding second = r.findings[0];
  second.term = spec::Term::specular;
  second.pixel = std::array<int, 2>{30, 31};
  r.findings.push_back(second);
  const std::string text = summary(r, false);
  const std::string header = "[" + code_name(r.findings[0].code) + "]";
  EXPECT_EQ(text.find(header), text.rfind(header)) << text;  // the words once
  EXPECT_NE(text.find("diffuse at pixel (12, 40)"), std::string::npos) << text;
  EXPECT_NE(text.find("specular at pixel (30, 31)"), std::string::npos) << text;
  const std::string hint = "try: " + r.findings[0].hint;
  EXPECT_EQ(text.find(hint), text.rfind(hint)) << text;  // and the hint once
}

}  // namespace
}  // namespace grader::report
