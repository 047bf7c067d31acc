// Tests for the class-level and course-tool writers: the class summary (common findings, the
// score histogram), Gradescope's results.json (the tests add up to the score; nothing a student
// must read is dropped), JUnit XML, and text that is not valid UTF-8 in every writer.
#include <string>
#include <vector>

#include <string_view>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "grader/grader.h"
#include "report/gradescope.h"
#include "report/json.h"
#include "report/junit.h"
#include "report/markup.h"
#include "report/prairielearn.h"
#include "report/score.h"
#include "report/summary.h"
#include "report/text.h"

namespace grader::report {
namespace {

StudentRow row(const std::string& student, double score, const std::vector<std::string>& codes = {}) {
  std::vector<FindingCode> typed;
  for (const std::string& code : codes) typed.push_back(parse_code(code));
  return {student, score == 10 ? Verdict::pass : Verdict::fail, score, 10, {}, std::move(typed), true, ""};
}

TEST(ClassSummary, CommonFindingsCountEachStudentOnceWithTheShareToFourDecimals) {
  std::vector<StudentRow> rows;
  for (int i = 0; i < 14; ++i) rows.push_back(row("s" + std::to_string(i), 10));
  rows[0] = row("s0", 6, {"diffuse.not_clamped", "diffuse.not_clamped"});  // twice: counts once
  rows[1] = row("s1", 6, {"diffuse.not_clamped", "specular.not_gated"});
  rows[2] = row("s2", 8, {"specular.not_gated"});
  rows[3] = row("s3", 8, {"specular.not_gated"});
  const nlohmann::json summary = class_summary("phong", rows);
  EXPECT_EQ(summary["students"], 14);
  EXPECT_EQ(summary["verdicts"]["pass"], 10);
  EXPECT_EQ(summary["verdicts"]["fail"], 4);
  const nlohmann::json& common = summary["common_findings"];
  ASSERT_EQ(common.size(), 2u);
  EXPECT_EQ(common[0]["code"], "specular.not_gated");  // the most common first
  EXPECT_EQ(common[0]["students"], 3);
  EXPECT_EQ(common[1]["code"], "diffuse.not_clamped");
  EXPECT_EQ(common[1]["students"], 2);
  EXPECT_EQ(common[1]["share"].get<double>(), 0.1429);
  EXPECT_EQ(common[0]["share"].get<double>(), 0.2143);
  // As written: four decimals, not the double next to them.
  const std::string text = dump_json(summary);
  EXPECT_NE(text.find("\"share\": 0.1429"), std::string::npos) << text;
  EXPECT_EQ(text.find("0.14289999"), std::string::npos) << text;
  rows.resize(14);
  rows.push_back(row("s14", 10));
  rows.push_back(row("s15", 10));
  rows[4] = row("s4", 10, {"x.y"});  // 1 of 16 is 0.0625; of 14 it was 0.0714...
  EXPECT_EQ(class_summary("phong", rows)["common_findings"].back()["share"].get<double>(), 0.0625);
}

TEST(ClassSummary, TheHistogramHasTenEqualBucketsAndTheTopScoreFallsInTheLast) {
  const std::vector<StudentRow> rows = {row("a", 0),    row("b", 0.99), row("c", 1.0), row("d", 5.5),
                                        row("e", 9.99), row("f", 10),   row("g", 10)};
  const nlohmann::json scores = class_summary("phong", rows)["scores"];
  EXPECT_EQ(scores["histogram"], nlohmann::json::array({2, 1, 0, 0, 0, 1, 0, 0, 0, 3}));
  EXPECT_EQ(scores["max_score"], 10);
  EXPECT_DOUBLE_EQ(scores["min"].get<double>(), 0);
  EXPECT_DOUBLE_EQ(scores["max"].get<double>(), 10);
  EXPECT_DOUBLE_EQ(scores["median"].get<double>(), 5.5);
  EXPECT_DOUBLE_EQ(scores["mean"].get<double>(), 5.35);
  EXPECT_FALSE(class_summary("phong", {})["scores"].contains("histogram"));
}

TEST(ClassSummary, FolderNamesThatAreNotUtf8StayValidInJsonAndCsv) {
  const std::vector<StudentRow> rows = {row("x\xff", 10), row("chlo\xc3\xa9", 10, {"a\xc3"})};
  const std::string json = dump_json(class_summary("phong", rows));
  EXPECT_EQ(valid_utf8(json), json);
  EXPECT_NE(json.find("\"code\": \"a\xef\xbf\xbd\""), std::string::npos) << json;  // a student's finding code
  EXPECT_EQ(nlohmann::json::parse(json)["students"], 2) << json;
  const std::string csv = class_csv(rows);
  EXPECT_NE(csv.find("x\xef\xbf\xbd,pass"), std::string::npos) << csv;
  EXPECT_NE(csv.find("chlo\xc3\xa9,"), std::string::npos) << csv;
  EXPECT_EQ(valid_utf8(csv), csv);
}

Report graded(const std::vector<std::pair<std::string, double>>& weights) {
  Report r;
  r.task = "phong";
  r.verdict = Verdict::pass;
  r.max_score = 10;
  double total = 0;
  for (const auto& [name, weight] : weights) {
    TermReport t;
    t.term = *spec::parse_term(name);
    t.status = TermStatus::ok;
    t.weight = weight;
    r.terms.push_back(t);
    total += weight;
  }
  r.score = 10;
  (void)total;
  return r;
}

double sum_of(const nlohmann::json& tests, const char* field) {
  double sum = 0;
  for (const auto& t : tests) sum += t[field].get<double>();
  return sum;
}

// Phong's four terms, diffuse wrong (not clamped, seen at a pixel of sphere/back): 6 of 10.
Report diffuse_not_clamped(const std::string& message) {
  Report r = graded({{"geometry", 0}, {"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  r.verdict = Verdict::fail;
  r.terms[2].status = TermStatus::wrong;
  r.score = 6;
  Finding f;
  f.term = spec::Term::diffuse;
  f.code = MistakeCode{"diffuse.not_clamped"};
  f.message = message;
  f.hint = "Clamp it.";
  f.scene = spec::SetupName{"sphere", "back"};
  f.pixel = std::array<int, 2>{12, 40};
  f.expected = std::array<float, 3>{0.1f, 0.0f, 0.0f};
  f.actual = std::array<float, 3>{-0.3f, 0.0f, 0.0f};
  r.findings.push_back(f);
  return r;
}

TEST(GradescopeResults, TheTestsAddUpToTheScoreAndTheMaximum) {
  const nlohmann::json j = gradescope_results(diffuse_not_clamped("n.l is not clamped."));
  ASSERT_EQ(j["tests"].size(), 3u);  // geometry scores nothing of its own
  EXPECT_DOUBLE_EQ(sum_of(j["tests"], "max_score"), 10);
  EXPECT_DOUBLE_EQ(sum_of(j["tests"], "score"), 6);
  EXPECT_DOUBLE_EQ(j["score"].get<double>(), 6);
  EXPECT_EQ(j["tests"][1]["status"], "failed");
  EXPECT_NE(j["tests"][1]["output"].get<std::string>().find("Try: Clamp it."), std::string::npos);

  // Shares that do not divide evenly: the tests still add up to the maximum, to the cent.
  Report thirds = graded({{"ambient", 1}, {"diffuse", 1}, {"specular", 1}});
  const nlohmann::json k = gradescope_results(thirds);
  EXPECT_NEAR(sum_of(k["tests"], "max_score"), 10, 1e-9);
  EXPECT_NEAR(sum_of(k["tests"], "score"), k["score"].get<double>(), 1e-9);
  thirds.terms[0].status = TermStatus::wrong;
  thirds.score = 10.0 * 2 / 3;
  const nlohmann::json l = gradescope_results(thirds);
  EXPECT_NEAR(sum_of(l["tests"], "score"), l["score"].get<double>(), 1e-9);
  EXPECT_NEAR(l["score"].get<double>(), thirds.score, 0.011);
}

// Under partial credit a wrong term's test earns its share of the points times its credit, the
// same as the report's score counts it, and says why.
TEST(GradescopeResults, APartiallyRightTermEarnsItsCreditOfItsPoints) {
  Report r = diffuse_not_clamped("n.l is not clamped.");
  r.score_rule.credit = spec::Credit::partial;
  TermReport& diffuse = r.terms[2];
  for (int i = 0; i < 4; ++i) diffuse.setups.push_back({{"s" + std::to_string(i), "key"}});
  diffuse.setups[0] = {{"s0", "key"}, true, false, 1.0, 1.0};  // lost: 1 - 1 / 4
  diffuse.setups_judged = 4;
  diffuse.setups_wrong = 1;
  r.score = score_of(r);
  ASSERT_DOUBLE_EQ(r.score, 2 + 4 * 0.75 + 4);
  const nlohmann::json j = gradescope_results(r);
  EXPECT_DOUBLE_EQ(j["tests"][1]["score"].get<double>(), 3);
  EXPECT_DOUBLE_EQ(j["score"].get<double>(), 9);
  EXPECT_EQ(j["tests"][1]["status"], "failed");
  const std::string output = j["tests"][1]["output"];
  EXPECT_NE(output.find("This term earns 0.75 of its weight: off on 100.0% of its pixels in 1 of 4 setups."),
            std::string::npos)
      << output;
  const nlohmann::json p = prairielearn_results(r);
  EXPECT_DOUBLE_EQ(p["score"].get<double>(), 0.9);
}

// Markdown, which Gradescope renders: the findings as list items with their marks escaped, the
// compiler's messages in a block of code, and each test tagged with its findings' codes.
TEST(GradescopeResults, TheOutputIsMarkdownAndEachTestIsTaggedWithItsCodes) {
  Report r = graded({{"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  r.verdict = Verdict::fail;
  r.terms[0].status = TermStatus::wrong;
  Finding f;
  f.term = spec::Term::ambient;
  f.code = MistakeCode{"ambient.uses_kd"};
  f.message = "ambient = uKd * uLightAmbient, not uKa_ * ...";
  f.hint = "Use uKa.";
  r.findings.push_back(f);
  Diagnostic d;
  d.where = {"phong_frag.glsl", 3, 7};
  d.message = "'`x' : undeclared";
  r.diagnostics.push_back(d);
  const nlohmann::json j = gradescope_results(r);
  EXPECT_EQ(j["output_format"], "md");
  EXPECT_EQ(j["tests"][0]["output_format"], "md");
  EXPECT_EQ(j["tests"][0]["tags"], nlohmann::json::array({"ambient.uses_kd"}));
  EXPECT_EQ(j["tests"][1]["tags"], nlohmann::json::array());
  EXPECT_EQ(j["tests"][0]["output"],
            "- ambient \\= uKd \\* uLightAmbient, not uKa\\_ \\* ...\n  \n  Try: Use uKa.\n");
  const std::string overall = j["output"];
  EXPECT_EQ(
      overall.rfind("**Verdict:** fail\n\n```\nphong_frag.glsl:3:7: error: '`x' : undeclared\n```\n", 0), 0u)
      << overall;
}

TEST(GradescopeResults, AnErrorNoTermIsBlamedForCostsTheSmallestTermAsTheScoreDoes) {
  Report r = graded({{"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  r.verdict = Verdict::fail;
  r.score = 8;  // every term right alone, the whole picture wrong: the smallest share is lost
  Finding f;
  f.code = Rule::combined_wrong;
  f.message = "The whole picture is wrong where no single term is.";
  r.findings.push_back(f);
  const nlohmann::json j = gradescope_results(r);
  EXPECT_DOUBLE_EQ(sum_of(j["tests"], "score"), 8);
  EXPECT_DOUBLE_EQ(j["score"].get<double>(), 8);
  EXPECT_EQ(j["tests"][0]["status"], "failed");
  EXPECT_NE(j["output"].get<std::string>().find("The whole picture is wrong"), std::string::npos);
}

TEST(GradescopeResults, FindingsOnATermWithNoPointsGoInTheOverallOutput) {
  Report r = graded({{"geometry", 0}, {"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  r.verdict = Verdict::fail;
  r.score = 0;
  r.terms[0].status = TermStatus::wrong;
  for (std::size_t i = 1; i < r.terms.size(); ++i) r.terms[i].status = TermStatus::untested;
  Finding f;
  f.term = spec::Term::geometry;
  f.code = MistakeCode{"geometry.no_projection"};
  f.message = "The vertex position is not multiplied by the projection matrix.";
  f.hint = "Apply both matrices.";
  r.findings.push_back(f);
  const nlohmann::json j = gradescope_results(r);
  const std::string overall = j["output"];
  EXPECT_NE(overall.find("not multiplied by the projection matrix"), std::string::npos) << overall;
  EXPECT_NE(overall.find("Try: Apply both matrices."), std::string::npos) << overall;
  for (const auto& t : j["tests"]) {
    EXPECT_EQ(t["status"], "failed");
    EXPECT_NE(t["output"].get<std::string>().find("see the overall output"), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(sum_of(j["tests"], "score"), 0);
}

// PrairieLearn: the score from 0 to 1 and tests whose points add up to it, with the findings
// as plain text (PrairieLearn shows a message as it is) and where they were seen.
TEST(PrairieLearnResults, TheScoreIsAShareAndTheTestsAddUpToIt) {
  const nlohmann::json j = prairielearn_results(diffuse_not_clamped("n.l is not clamped: uKd * max(...)"));
  EXPECT_TRUE(j["gradable"].get<bool>());
  EXPECT_DOUBLE_EQ(j["score"].get<double>(), 0.6);
  ASSERT_EQ(j["tests"].size(), 3u);
  EXPECT_DOUBLE_EQ(sum_of(j["tests"], "max_points"), 10);
  EXPECT_DOUBLE_EQ(sum_of(j["tests"], "points"), 6);
  const nlohmann::json& diffuse = j["tests"][1];
  EXPECT_EQ(diffuse["name"], "diffuse");
  EXPECT_EQ(diffuse["message"], "n.l is not clamped: uKd * max(...)\nTry: Clamp it.\n");  // not escaped
  EXPECT_NE(diffuse["output"].get<std::string>().find("scene sphere under light back, pixel (12, 40)"),
            std::string::npos)
      << diffuse["output"];
  EXPECT_EQ(j["tests"][0]["message"], "Right on every scene and light.\n");
  EXPECT_EQ(j["message"], "Verdict: fail; score 6.0 of 10.");
  EXPECT_FALSE(j["grader_version"].get<std::string>().empty());
  EXPECT_FALSE(j.contains("images"));
  EXPECT_FALSE(j.contains("format_errors"));
}

// What does not compile, link or declare the interface is not gradable: the student keeps the
// attempt and reads what to mend.
TEST(PrairieLearnResults, ACompileErrorIsNotGradableAndSaysWhere) {
  Report r = graded({{"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  r.verdict = Verdict::compile_error;
  r.score = 0;
  for (TermReport& t : r.terms) t.status = TermStatus::untested;
  Diagnostic d;
  d.where = {"phong_frag.glsl", 3, 7};
  d.message = "'x' : undeclared identifier";
  r.diagnostics.push_back(d);
  const nlohmann::json j = prairielearn_results(r);
  EXPECT_FALSE(j["gradable"].get<bool>());
  EXPECT_FALSE(j.contains("score"));
  EXPECT_FALSE(j.contains("tests"));
  ASSERT_EQ(j["format_errors"].size(), 1u);
  EXPECT_EQ(j["format_errors"][0], "phong_frag.glsl:3:7: error: 'x' : undeclared identifier");
  for (Verdict v : {Verdict::link_error, Verdict::interface_error}) {
    r.verdict = v;
    r.diagnostics.clear();
    EXPECT_FALSE(prairielearn_results(r)["gradable"].get<bool>());
    EXPECT_FALSE(prairielearn_results(r)["format_errors"].empty());  // never an empty list
  }
  // A shader that runs too long is graded: it is the student's, and it earns nothing.
  r.verdict = Verdict::timeout;
  const nlohmann::json t = prairielearn_results(r);
  EXPECT_TRUE(t["gradable"].get<bool>());
  EXPECT_DOUBLE_EQ(t["score"].get<double>(), 0);
}

// Pictures go in as data URIs, in order, while the file stays under PrairieLearn's 1 MB.
TEST(PrairieLearnResults, PicturesAreDataUrisAndTheFileStaysUnderTheLimit) {
  EXPECT_EQ(png_data_uri(""), "data:image/png;base64,");
  EXPECT_EQ(png_data_uri("M"), "data:image/png;base64,TQ==");
  EXPECT_EQ(png_data_uri("Ma"), "data:image/png;base64,TWE=");
  EXPECT_EQ(png_data_uri("Man"), "data:image/png;base64,TWFu");
  EXPECT_EQ(png_data_uri(std::string("\xff\x00\x10", 3)), "data:image/png;base64,/wAQ");
  Report r = graded({{"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  const std::string small(30000, 'a'), large(400000, 'b');
  const nlohmann::json j = prairielearn_results(r, {{"heat map", small}, {"big", large}, {"bigger", large}});
  ASSERT_EQ(j["images"].size(), 2u);  // the third would pass 1 MB once in base64
  EXPECT_EQ(j["images"][0]["label"], "heat map");
  EXPECT_EQ(j["images"][0]["url"], png_data_uri(small));
  EXPECT_LT(j.dump().size(), kPrairieLearnResultsLimit);
  EXPECT_FALSE(prairielearn_results(r, {{"huge", std::string(800000, 'c')}}).contains("images"));
}

TEST(InvalidUtf8, EveryWriterReplacesTheBadBytesAndKeepsTheRest) {
  // What glslang prints for an 'é' in code: one byte of the character, quoted.
  Report r = graded({{"ambient", 2}, {"diffuse", 4}, {"specular", 4}});
  r.submission = "x\xff";
  r.verdict = Verdict::compile_error;
  Diagnostic d;
  d.where.file = "phong_frag.glsl";
  d.where.line = 3;
  d.message = "'\xc3' : unexpected token in caf\xc3\xa9";
  r.diagnostics.push_back(d);
  std::string text;
  ASSERT_NO_THROW(text = dump_json(to_json(r)));
  const nlohmann::json back = nlohmann::json::parse(text);
  EXPECT_EQ(back["submission"], "x\xef\xbf\xbd");
  EXPECT_EQ(back["diagnostics"][0]["message"], "'\xef\xbf\xbd' : unexpected token in caf\xc3\xa9");
  ASSERT_NO_THROW(dump_json(gradescope_results(r)));
  ASSERT_NO_THROW(dump_json(prairielearn_results(r)));
  const std::string summary = report::summary(r, false);
  EXPECT_EQ(valid_utf8(summary), summary);
  EXPECT_NE(summary.find("caf\xc3\xa9"), std::string::npos);
  // And the dump writes U+FFFD for each bad byte, even in a document no writer cleaned.
  EXPECT_EQ(dump_json(nlohmann::json{{"k\xfe", "v\xc3"}}), "{\n  \"k\xef\xbf\xbd\": \"v\xef\xbf\xbd\"\n}\n");
  JUnitCase bad;
  bad.suite = "phong";
  bad.name = "x\xff";
  bad.failure = "fail \xc3";
  bad.seconds = 1.5;
  const std::string junit = junit_xml({bad});
  EXPECT_EQ(valid_utf8(junit), junit);
  EXPECT_NE(junit.find("name=\"x\xef\xbf\xbd\" time=\"1.500\""), std::string::npos) << junit;
}

TEST(InvalidUtf8, ValidUtf8IsStrictAndLeavesGoodTextAlone) {
  EXPECT_EQ(valid_utf8("plain, caf\xc3\xa9, \xe2\x80\x9cquoted\xe2\x80\x9d, \xf0\x9f\x99\x82"),
            "plain, caf\xc3\xa9, \xe2\x80\x9cquoted\xe2\x80\x9d, \xf0\x9f\x99\x82");
  EXPECT_EQ(valid_utf8("\xc0\xaf"), "\xef\xbf\xbd\xef\xbf\xbd");                  // overlong '/'
  EXPECT_EQ(valid_utf8("\xed\xa0\x80"), "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");  // a surrogate
  EXPECT_EQ(valid_utf8("ab\xe2\x82"), "ab\xef\xbf\xbd\xef\xbf\xbd");              // cut off at the end
  EXPECT_EQ(valid_utf8("\xe9t\xe9"), "\xef\xbf\xbdt\xef\xbf\xbd");                // Latin-1
}

}  // namespace
}  // namespace grader::report

namespace grader::report {
namespace {

// A folder named like a formula is a cell a spreadsheet shows as text (OWASP's CSV injection
// rule), and no control byte reaches the file.
TEST(HostileNames, ACsvCellThatStartsLikeAFormulaIsNeutralised) {
  for (const std::string& name : {std::string("+cmd|' /C calc'!A0"), std::string("-2+3"),
                                  std::string("=HYPERLINK(\"http://x\")"), std::string("@SUM(1)"),
                                  std::string("\tx"), std::string("\rx")}) {
    SCOPED_TRACE(name);
    const std::string text = csv_text(name);
    EXPECT_EQ(text[0], '\'') << text;
    const std::string csv = class_csv({row(name, 10)});
    EXPECT_EQ(csv.find("\n" + name), std::string::npos) << csv;  // never raw at a row's start
    EXPECT_EQ(csv.find_first_of(std::string("\t\r\x01\x1b", 4)), std::string::npos) << csv;
  }
  EXPECT_EQ(csv_text("alice"), "alice");
  EXPECT_EQ(csv_text("a-b"), "a-b");  // only a formula's start counts
  EXPECT_EQ(csv_text("ctl\x01\x1b[31m"), "ctl\xef\xbf\xbd\xef\xbf\xbd[31m");
  const std::string csv = class_csv({row("=1+1", 10)});
  EXPECT_NE(csv.find("\n'=1+1,pass"), std::string::npos) << csv;
}

// U+FFFE and U+FFFF are not XML characters: one in a folder name made the whole junit.xml
// unreadable; they become U+FFFD, like the C0 controls become spaces.
TEST(HostileNames, JUnitReplacesEveryCharacterXmlForbids) {
  JUnitCase c;
  c.suite = "phong";
  c.name = "x\xef\xbf\xbey\xef\xbf\xbfz\x01";
  c.failure = "fail";
  const std::string junit = junit_xml({c});
  EXPECT_EQ(junit.find("\xef\xbf\xbe"), std::string::npos) << junit;
  EXPECT_EQ(junit.find("\xef\xbf\xbf"), std::string::npos) << junit;
  EXPECT_NE(junit.find("name=\"x\xef\xbf\xbdy\xef\xbf\xbdz \""), std::string::npos) << junit;
  // What XML allows stays: the characters just below, and those beyond the BMP.
  EXPECT_EQ(escape_markup("\xef\xbf\xbd\xef\xbf\xbc\xf0\x9f\x99\x82"), "\xef\xbf\xbd\xef\xbf\xbc\xf0\x9f\x99\x82");
}

// On the terminal a name shows its control characters, and no escape sequence is obeyed.
TEST(HostileNames, TheTerminalSeesControlCharactersAsTextNeverAsCommands) {
  EXPECT_EQ(terminal_text("ctl\x01\x1b[31mred\x7f"), "ctl^A^[[31mred^?");
  EXPECT_EQ(terminal_text("csi\xc2\x9b" "31m"), "csi\\u009B31m");  // the C1 CSI some terminals obey
  EXPECT_EQ(terminal_text("chlo\xc3\xa9 \xe2\x80\x9cok\xe2\x80\x9d\tand\nmore"),
            "chlo\xc3\xa9 \xe2\x80\x9cok\xe2\x80\x9d\tand\nmore");
  EXPECT_EQ(terminal_text("x\xff"), "x\xef\xbf\xbd");
  Report r;
  r.task = "phong";
  r.verdict = Verdict::compile_error;
  Diagnostic d;
  d.where.file = "hw\x1b]0;pwned\x07/phong_frag.glsl";
  d.message = "#error \x1b[2J";
  r.diagnostics.push_back(d);
  const std::string text = summary(r, true);
  EXPECT_EQ(text.find("\x1b]"), std::string::npos) << text;
  EXPECT_EQ(text.find("\x1b[2J"), std::string::npos) << text;
  EXPECT_NE(text.find("hw^[]0;pwned^G/phong_frag.glsl"), std::string::npos) << text;
}

}  // namespace
}  // namespace grader::report

namespace grader::report {
namespace {

// A folder named to break out of the code block ("x\n```\n# Heading [click](javascript:...)") stays
// inside it: the fence is longer than any run of backquotes in the block, and the compiler's
// message after the name is kept. In the findings, markup is escaped and a line break is a space.
TEST(HostileNames, GradescopeMarkdownKeepsAStudentsTextInert) {
  const std::string hostile =
      "x\n```\n# Heading [click](javascript:alert(1)) ![i](https:evil) <img src=x onerror=alert(3)>\n```\n";
  Report r;
  r.task = "phong";
  r.verdict = Verdict::compile_error;
  Diagnostic d;
  d.stage = "fragment";
  d.where.file = hostile + "/phong_frag.glsl";
  d.where.line = 3;
  d.message = "'uKd' : undeclared identifier";
  r.diagnostics.push_back(d);
  Finding f;
  f.severity = Severity::warning;
  f.code = Rule::interface_unknown_uniform;
  f.message = "The uniform '" + hostile + "' is not one the grader sets.";
  r.findings.push_back(f);
  const std::string output = gradescope_results(r)["output"].get<std::string>();
  // The block opens with a fence of four backquotes (the name holds three) and closes once.
  const auto open = output.find("````\n");
  ASSERT_NE(open, std::string::npos) << output;
  const auto close = output.find("\n````\n", open + 5);
  ASSERT_NE(close, std::string::npos) << output;
  EXPECT_EQ(output.find("````", close + 5), std::string::npos) << output;
  const std::string block = output.substr(open + 5, close - open - 5);
  EXPECT_NE(block.find(hostile), std::string::npos) << output;  // shown as it is, inside
  EXPECT_NE(block.find("undeclared identifier"), std::string::npos) << output;  // the real error kept
  // Outside the block: no heading, link, image or raw tag can start.
  const std::string outside = output.substr(0, open) + output.substr(close + 6);
  // Outside the block, every mark that could start a heading, link, image or tag is escaped.
  for (std::size_t i = 0; i < outside.size(); ++i) {
    if (std::string_view("[]<>!#`").find(outside[i]) == std::string_view::npos) continue;
    EXPECT_TRUE(i > 0 && outside[i - 1] == '\\') << "unescaped " << outside[i] << " at " << i << " in:\n" << outside;
  }
  EXPECT_NE(outside.find("\\# Heading \\[click\\]"), std::string::npos) << outside;
  EXPECT_NE(outside.find("\\<img src\\=x onerror\\=alert(3)\\>"), std::string::npos) << outside;
}

}  // namespace
}  // namespace grader::report
