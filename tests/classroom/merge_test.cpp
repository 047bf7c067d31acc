// Tests for classroom/merge: `--shard K/N` parsed strictly, the shard summaries checked before a
// merge, and the class summary merged from the reports with each problem in words.
#include "classroom/merge.h"

#include "classroom/bulk.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "support/temp_folder.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

class MergeTest : public grader::support::TempFolderTest {
 protected:
  void write(const fs::path& path, const nlohmann::json& j) {
    fs::create_directories(path.parent_path());
    std::ofstream(path) << j.dump();
  }
  void shard(int index, int count, int students) {
    write(dir_ / ("summary." + std::to_string(index) + ".json"),
          {{"students", students}, {"shard", {{"index", index}, {"count", count}}}});
  }
  void report(const std::string& student, const std::string& task, const std::string& verdict) {
    write(dir_ / student / "report.json",
          {{"task", task},
           {"verdict", verdict},
           {"score", verdict == "pass" ? 10 : 6},
           {"max_score", 10},
           {"terms", {{"diffuse", {{"status", verdict == "pass" ? "ok" : "wrong"}}}}},
           {"findings", nlohmann::json::array()}});
  }
};

TEST(MergeShard, ParseTakesKOverNAndNothingElse) {
  const Result<Shard> shard = parse_shard("2/8");
  ASSERT_TRUE(shard.has_value()) << shard.error().message;
  EXPECT_EQ(shard->index, 2);
  EXPECT_EQ(shard->count, 8);
  for (const char* bad : {"8/8", "1/3junk", "1/", "/3", "1/3/5", "2/1", "1.5/3", "-1/3", "+1/3", " 1/3", ""}) {
    const Result<Shard> wrong = parse_shard(bad);
    ASSERT_FALSE(wrong.has_value()) << bad;
    EXPECT_EQ(wrong.error().message, std::string("--shard takes K/N with 0 <= K < N, e.g. --shard 2/8 (got '") + bad + "')");
  }
}

TEST_F(MergeTest, ShardsNotShardedCountNothing) {
  auto students = check_shards(dir_.string());
  ASSERT_TRUE(students.has_value()) << format_problem(students.error());
  EXPECT_EQ(*students, 0u);
}

TEST_F(MergeTest, ShardsAllThereAddUpTheirStudents) {
  shard(0, 2, 3);
  shard(1, 2, 4);
  auto students = check_shards(dir_.string());
  ASSERT_TRUE(students.has_value()) << format_problem(students.error());
  EXPECT_EQ(*students, 7u);
}

TEST_F(MergeTest, ShardsMissingAreNamed) {
  shard(0, 3, 3);
  auto students = check_shards(dir_.string());
  ASSERT_FALSE(students.has_value());
  EXPECT_EQ(students.error().message, "shards 1/3, 2/3 have not finished (no summary of them in " +
                                          dir_.string() +
                                          "); run `grader grade ... --shard K/N` for each, then merge again");
  shard(2, 3, 3);
  EXPECT_EQ(check_shards(dir_.string()).error().message,
            "shard 1/3 has not finished (no summary of it in " + dir_.string() +
                "); run `grader grade ... --shard K/N` for each, then merge again");
}

TEST_F(MergeTest, ShardsOfTwoRunsDisagree) {
  shard(0, 2, 3);
  shard(1, 3, 3);
  EXPECT_EQ(check_shards(dir_.string()).error().message,
            "the shard summaries in " + dir_.string() +
                " disagree: summary.1.json is one of 3 shards, summary.0.json one of 2; remove the summaries "
                "of the older run and grade again");
}

TEST_F(MergeTest, ShardSummaryThatIsNotOneIsNamed) {
  std::ofstream(dir_ / "summary.0.json") << "{";
  EXPECT_EQ(check_shards(dir_.string()).error().message,
            (dir_ / "summary.0.json").string() +
                " is not a shard summary of `grader grade --shard`; remove it, or grade that shard again");
}

TEST_F(MergeTest, ReportsMergeIntoTheClassSummary) {
  report("bob", "phong", "fail");
  report("alice", "phong", "pass");
  std::ofstream(dir_ / "alice" / "report.html") << "<html></html>";
  auto merged = merge_reports(dir_.string());
  ASSERT_TRUE(merged.has_value()) << format_problem(merged.error());
  EXPECT_EQ(*merged, 2u);
  std::ifstream in(dir_ / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_EQ(summary["students"], 2);
  EXPECT_EQ(summary["task"], "phong");
  EXPECT_TRUE(fs::exists(dir_ / "summary.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "index.html"));
}

TEST_F(MergeTest, ReportsWithProblemsAreRefusedInWords) {
  EXPECT_EQ(merge_reports((dir_ / "nothing-here").string()).error().message,
            "the results folder '" + (dir_ / "nothing-here").string() + "' does not exist");
  EXPECT_EQ(merge_reports(dir_.string()).error().message, "no reports under " + dir_.string());
  report("alice", "phong", "pass");
  report("bob", "blinn", "pass");
  const std::string bob = (dir_ / "bob" / "report.json").string();
  EXPECT_EQ(merge_reports(dir_.string()).error().message,
            bob + " is a report for task 'blinn', the others are for 'phong'");
  std::ofstream(bob) << "{";
  EXPECT_EQ(merge_reports(dir_.string()).error().message,
            bob + " is not a whole report; grade that student again");
  fs::remove_all(dir_ / "bob");
  shard(0, 1, 5);
  EXPECT_EQ(merge_reports(dir_.string()).error().message,
            "the shards graded 5 students, but " + dir_.string() +
                " holds 1 reports; grade the missing ones again");
  EXPECT_FALSE(fs::exists(dir_ / "summary.json"));
}

TEST(MergeRows, JUnitCasesFailWithTheVerdictAndCodes) {
  StudentResult pass, fail;
  pass.student = "alice";
  pass.verdict = Verdict::pass;
  fail.student = "bob";
  fail.verdict = Verdict::fail;
  fail.codes = {MistakeCode{"diffuse.not_clamped"}, MistakeCode{"specular.not_gated"}};
  fail.seconds = 1.5;
  const auto cases = student_cases("phong", {pass, fail});
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].suite, "phong");
  EXPECT_EQ(cases[0].failure, "");
  EXPECT_EQ(cases[1].name, "bob");
  EXPECT_EQ(cases[1].failure, "fail diffuse.not_clamped specular.not_gated");
  EXPECT_EQ(cases[1].seconds, 1.5);
}

// A mistake that explains two terms is two findings with one code: the student has it once, in
// the class summary as in JUnit.
TEST(MergeRows, OneMistakeOnTwoTermsIsOneCodeOfTheStudent) {
  const grader::support::ScopedTestFolder folder;
  const fs::path path = folder.path() / "report.json";
  std::ofstream(path) << R"({"task": "phong", "verdict": "fail", "score": 2, "max_score": 10,
    "terms": {"diffuse": {"status": "wrong"}, "specular": {"status": "wrong"}},
    "findings": [
      {"severity": "error", "code": "diffuse.no_attenuation", "term": "diffuse", "message": "m", "hint": "h"},
      {"severity": "error", "code": "diffuse.no_attenuation", "term": "specular", "message": "m", "hint": "h"},
      {"severity": "warning", "code": "interface.uniform_unused", "message": "w"}]})";
  auto result = read_result(path.string());
  fs::remove(path);
  ASSERT_TRUE(result.has_value()) << format_problem(result.error());
  EXPECT_EQ(result->codes, std::vector<FindingCode>{MistakeCode{"diffuse.no_attenuation"}});
  EXPECT_EQ(result->feedback, std::vector<std::string>{"m Try: h"});
  EXPECT_EQ(result->wrong, (std::vector<spec::Term>{spec::Term::diffuse, spec::Term::specular}));
}


// The class index's word on a student whose shaders were not judged: the first error (not a
// warning before it) with its place, one line, cut short on a character's boundary.
TEST(SummaryRow, AStudentNotJudgedCarriesTheirFirstErrorWithItsPlace) {
  StudentResult result;
  result.verdict = Verdict::compile_error;
  Diagnostic warning;
  warning.where = {"phong.vert", 3, 1};
  warning.severity = Severity::warning;
  warning.message = "'attribute' is deprecated";
  Diagnostic error;
  error.where = {"phong.frag", 12, 5};
  error.message = "'normalise' : no matching overloaded function found\nsecond line";
  result.diagnostics = {warning, error};
  EXPECT_EQ(summary_row("dan", result, "/nonexistent").problem,
            "phong.frag:12:5: 'normalise' : no matching overloaded function found");
  // Long, and with a character of two bytes where it is cut.
  result.diagnostics = {error};
  result.diagnostics[0].message = std::string(135, 'x') + "\xC3\xA9\xC3\xA9\xC3\xA9" + std::string(40, 'y');
  const std::string cut = summary_row("dan", result, "/nonexistent").problem;
  EXPECT_LE(cut.size(), 160u);
  EXPECT_TRUE(cut.ends_with("...")) << cut;
  const std::string kept = cut.substr(0, cut.size() - 3);
  EXPECT_NE(static_cast<unsigned char>(kept.back()) & 0xC0, 0xC0u) << "cut after a lead byte";
  if ((static_cast<unsigned char>(kept.back()) & 0xC0) == 0x80) {
    EXPECT_EQ(static_cast<unsigned char>(kept[kept.size() - 2]), 0xC3u);
  }
  // Out of time: no compiler message, the feedback's first line.
  StudentResult slow;
  slow.verdict = Verdict::timeout;
  slow.feedback = {"Grading took longer than 10 s.\nTry: look for a loop"};
  EXPECT_EQ(summary_row("erin", slow, "/nonexistent").problem, "Grading took longer than 10 s.");
  // Judged students carry none.
  StudentResult judged;
  judged.verdict = Verdict::fail;
  judged.diagnostics = {warning};
  EXPECT_EQ(summary_row("fay", judged, "/nonexistent").problem, "");
}

}  // namespace
}  // namespace grader::runner
