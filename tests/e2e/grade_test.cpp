// `grader grade` over a class with hostile folders, crashing and hanging workers, a kill -9
// and a resume: every good submission's report is right and nothing is lost or graded twice.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "command.h"

namespace {

namespace fs = std::filesystem;

using grader::testing::CommandResult;
using grader::testing::read_json;
using grader::testing::slurp;

CommandResult grader(const std::string& arguments, const std::string& environment = "") {
  return grader::testing::run_grader(arguments, environment);
}

const fs::path kSamples = fs::path(GRADER_SOURCE_DIR) / "submissions" / "phong";

class GradeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("grader_grade_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    root_ = dir_ / "class";
    fs::create_directories(root_);
    // Good submissions, copied under student names (one with a space and unicode).
    copy("reference", "alice");
    copy("mistake-diffuse-not-clamped", "bob");
    copy("mistake-specular-not-gated", "chloé martin");
    copy("compile-error-typo", "dan");
    copy("correct-manual-reflect", "erin");
    // Hostile folders.
    fs::copy(fs::path(GRADER_SOURCE_DIR) / "tests/data/hostile/endless-loop", root_ / "loop");
    fs::create_directories(root_ / "empty");
    fs::create_directories(root_ / "binary");
    std::ofstream(root_ / "binary" / "phong_vert.glsl", std::ios::binary) << std::string(
        "\x7f"
        "ELF\0\0\x01",
        7);
    std::ofstream(root_ / "binary" / "phong_frag.glsl", std::ios::binary)
        << std::string("\xff\xfe\x00\x41", 4);
    fs::create_directories(root_ / "leak");  // shader files that are links to a secret elsewhere
    std::ofstream(dir_ / "secret.txt") << "THE-SECRET-ANSWER-42";
    fs::create_symlink(dir_ / "secret.txt", root_ / "leak" / "phong_vert.glsl");
    fs::create_symlink(dir_ / "secret.txt", root_ / "leak" / "phong_frag.glsl");
    fs::create_directories(root_ / "include");
    fs::copy(kSamples / "reference" / "phong_vert.glsl", root_ / "include" / "phong_vert.glsl");
    std::ofstream(root_ / "include" / "phong_frag.glsl")
        << "#version 330 core\n#include \"" << (dir_ / "secret.txt").string()
        << "\"\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n";
    fs::create_directories(root_ / "huge");
    fs::copy(kSamples / "reference" / "phong_vert.glsl", root_ / "huge" / "phong_vert.glsl");
    std::ofstream(root_ / "huge" / "phong_frag.glsl") << std::string(600 * 1024, '/');
    fs::create_directory_symlink(kSamples / "reference", root_ / "linked-folder");  // not a student
  }
  void TearDown() override { fs::remove_all(dir_); }
  void copy(const std::string& sample, const std::string& student) {
    fs::copy(kSamples / sample, root_ / student);
  }
  nlohmann::json report(const std::string& student) {
    return read_json(dir_ / "out" / student / "report.json");
  }
  std::string all_reports() {
    std::string text;
    for (const auto& entry : fs::recursive_directory_iterator(dir_ / "out"))
      if (entry.is_regular_file()) text += slurp(entry.path());
    return text;
  }

  fs::path dir_, root_;
};

TEST_F(GradeTest, EverySubmissionGetsItsReportAndHostileOnesCostOnlyThemselves) {
  CommandResult r = grader("grade phong " + root_.string() + " --out " + (dir_ / "out").string() +
                           " --timeout 4 --workers 2 --junit " + (dir_ / "junit.xml").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(report("alice")["verdict"], "pass");
  EXPECT_EQ(report("bob")["verdict"], "fail");
  EXPECT_EQ(report("bob")["terms"]["diffuse"]["status"], "wrong");
  EXPECT_EQ(report("chloé martin")["terms"]["specular"]["status"], "wrong");
  EXPECT_EQ(report("dan")["verdict"], "compile_error");
  EXPECT_EQ(report("erin")["verdict"], "pass");
  EXPECT_EQ(report("loop")["verdict"], "timeout");
  for (const char* student : {"empty", "binary", "leak", "include", "huge"}) {
    SCOPED_TRACE(student);
    const nlohmann::json j = report(student);
    EXPECT_EQ(j["verdict"], "compile_error");
    ASSERT_FALSE(j["diagnostics"].empty());
    EXPECT_FALSE(j["diagnostics"][0]["message"].get<std::string>().empty());
  }
  EXPECT_NE(report("leak")["diagnostics"][0]["message"].get<std::string>().find("outside"),
            std::string::npos);
  EXPECT_NE(report("huge")["diagnostics"][0]["message"].get<std::string>().find("KiB"), std::string::npos);
  // Not a byte of a file outside a submission reaches any report, whatever the trick.
  EXPECT_EQ(all_reports().find("THE-SECRET-ANSWER-42"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "linked-folder"));

  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["students"], 11);
  EXPECT_EQ(summary["verdicts"]["pass"], 2);
  EXPECT_EQ(summary["verdicts"]["timeout"], 1);
  EXPECT_EQ(summary["verdicts"]["compile_error"], 6);
  const std::string csv = slurp(dir_ / "out" / "summary.csv");
  EXPECT_EQ(csv.rfind("student,verdict,score,max_score,wrong_terms,findings\n", 0), 0u);
  EXPECT_NE(csv.find("bob,fail,6,10,diffuse,diffuse.not_clamped"), std::string::npos) << csv;
  const std::string junit = slurp(dir_ / "junit.xml");
  EXPECT_NE(junit.find("tests=\"11\" failures=\"9\""), std::string::npos) << junit;
  EXPECT_NE(junit.find("name=\"alice\" time=\"0.000\"/>"), std::string::npos) << junit;
  EXPECT_NE(junit.find("<failure message=\"timeout submission.timeout\"/>"), std::string::npos) << junit;
}

TEST_F(GradeTest, ACrashingOrAbortingWorkerEndsOnlyItsSubmission) {
  for (const char* fault : {"segv:bob", "abort:dan"}) {
    SCOPED_TRACE(fault);
    fs::remove_all(dir_ / "out");
    CommandResult r =
        grader("grade phong " + root_.string() + " --out " + (dir_ / "out").string() + " --timeout 4",
               std::string("GRADER_FAULT_INJECTION=") + fault);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string victim = std::string(fault).substr(std::string(fault).find(':') + 1);
    const nlohmann::json crashed = report(victim);
    EXPECT_EQ(crashed["verdict"], "crash");
    EXPECT_EQ(crashed["findings"][0]["code"], "submission.crash");
    EXPECT_EQ(report("alice")["verdict"], "pass");
    EXPECT_EQ(report("erin")["verdict"], "pass");
    EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["students"], 11);
  }
}

TEST_F(GradeTest, RunningOutOfMemoryEndsOnlyThatSubmission) {
  CommandResult r = grader(
      "grade phong " + root_.string() + " --out " + (dir_ / "out").string() + " --timeout 8 --memory-mb 2048",
      "GRADER_FAULT_INJECTION=oom:bob");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(report("bob")["verdict"], "crash");
  EXPECT_NE(report("bob")["findings"][0]["message"].get<std::string>().find("memory limit of 2048 MB"),
            std::string::npos)
      << report("bob").dump(2);
  EXPECT_EQ(report("alice")["verdict"], "pass");
  EXPECT_EQ(report("chloé martin")["terms"]["specular"]["status"], "wrong");
  EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["students"], 11);
}

TEST_F(GradeTest, AKillMinusNineLosesNothingAndTheResumeGradesNothingTwice) {
  const fs::path out = dir_ / "out";
  // A clean run to compare with.
  ASSERT_EQ(grader("grade phong " + root_.string() + " --out " + (dir_ / "clean").string() + " --timeout 4")
                .exit_code,
            0);
  // The same run, killed with SIGKILL while the endless loop holds a worker.
  const pid_t child = fork();
  if (child == 0) {
    execl(GRADER_BINARY, GRADER_BINARY, "grade", "phong", root_.c_str(), "--out", out.c_str(), "--timeout",
          "30", "--workers", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until some reports exist, then kill the whole run.
  for (int i = 0; i < 200; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fs::exists(out / "dan" / "report.json")) break;
  }
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  // The workers die with their coordinator's pipes; give them a moment.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::map<std::string, fs::file_time_type> before;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "report.json"))
      before[entry.path().filename()] = fs::last_write_time(entry.path() / "report.json");
  ASSERT_FALSE(before.empty());
  ASSERT_LT(before.size(), 11u);
  // No half-written file under its own name: every file is written to a temporary and renamed.
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename();
    if (name.find(".tmp") != std::string::npos) continue;  // the resume clears these
    EXPECT_TRUE(name == "report.json" || name == "report.html" || entry.path().extension() == ".png")
        << entry.path();
    if (name == "report.json") {
      EXPECT_NO_THROW(read_json(entry.path())) << entry.path();
    }
  }

  CommandResult resumed = grader("grade phong " + root_.string() + " --out " + out.string() + " --timeout 4");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: " + std::to_string(before.size()) + " of 11"), std::string::npos)
      << resumed.output;
  for (const auto& [student, time] : before)  // what was graded before the kill was kept, not redone
    EXPECT_EQ(fs::last_write_time(out / student / "report.json"), time) << student;
  // And the result is the clean run's, report for report, apart from timing.
  for (const auto& entry : fs::directory_iterator(dir_ / "clean")) {
    if (!entry.is_directory()) continue;
    const std::string student = entry.path().filename();
    nlohmann::json a = read_json(entry.path() / "report.json"), b = read_json(out / student / "report.json");
    a.erase("timing");
    b.erase("timing");
    if (student == "loop") continue;  // its timeout was 30 s in the killed run, 4 s here
    EXPECT_EQ(a, b) << student;
    EXPECT_EQ(slurp(entry.path() / "report.html"), slurp(out / student / "report.html")) << student;
  }
  for (const auto& entry : fs::recursive_directory_iterator(out))  // nothing left of the killed run
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(GradeTest, CtrlCStopsCleanlyAndTheRunResumes) {
  const fs::path out = dir_ / "out";
  const pid_t child = fork();
  if (child == 0) {
    execl(GRADER_BINARY, GRADER_BINARY, "grade", "phong", root_.c_str(), "--out", out.c_str(), "--timeout",
          "4", "--workers", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 200 && !fs::exists(out / "bob" / "report.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);  // it did not finish its job, and says so
  std::size_t done = 0;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "report.json")) ++done;
  EXPECT_GT(done, 0u);
  EXPECT_LT(done, 11u);
  CommandResult resumed = grader("grade phong " + root_.string() + " --out " + out.string() + " --timeout 4");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: " + std::to_string(done) + " of 11"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(read_json(out / "summary.json")["students"], 11);
}

TEST_F(GradeTest, ReportsAreTheSameWhateverTheWorkerCount) {
  ASSERT_EQ(grader("grade phong " + root_.string() + " --out " + (dir_ / "one").string() +
                   " --workers 1 --timeout 4")
                .exit_code,
            0);
  ASSERT_EQ(grader("grade phong " + root_.string() + " --out " + (dir_ / "three").string() +
                   " --workers 3 --timeout 4")
                .exit_code,
            0);
  for (const auto& entry : fs::directory_iterator(dir_ / "one")) {
    if (!entry.is_directory()) continue;
    nlohmann::json a = read_json(entry.path() / "report.json");
    nlohmann::json b = read_json(dir_ / "three" / entry.path().filename() / "report.json");
    a.erase("timing");
    b.erase("timing");
    EXPECT_EQ(a.dump(2), b.dump(2)) << entry.path().filename();
    // The page and its pictures hold no timing at all.
    for (const auto& file : fs::recursive_directory_iterator(entry.path())) {
      if (file.path().extension() != ".html" && file.path().extension() != ".png") continue;
      EXPECT_EQ(slurp(file.path()), slurp(dir_ / "three" / fs::relative(file.path(), dir_ / "one")))
          << file.path();
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "one" / "bob" / "report.html"));
  EXPECT_EQ(slurp(dir_ / "one" / "summary.csv"), slurp(dir_ / "three" / "summary.csv"));
  EXPECT_EQ(slurp(dir_ / "one" / "index.html"), slurp(dir_ / "three" / "index.html"));
}

TEST_F(GradeTest, ShardsSplitTheClassAndTogetherCoverIt) {
  std::size_t total = 0;
  for (int k = 0; k < 3; ++k) {
    // One shard without pages, as a machine with no need of them would run it.
    CommandResult r =
        grader("grade phong " + root_.string() + " --out " + (dir_ / "out").string() +
               " --timeout 4 --shard " + std::to_string(k) + "/3" + (k == 1 ? " --no-html" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    total +=
        read_json(dir_ / "out" / ("summary." + std::to_string(k) + ".json"))["students"].get<std::size_t>();
  }
  EXPECT_EQ(total, 11u);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "index.html"));  // a shard knows only its part of the class
  // Sorted: alice binary bob chloé... ; shard 1 holds the second, fifth, ... student.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "alice" / "report.html"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "binary" / "report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "binary" / "report.json"));
  // The merge step builds the class summary from the shards' reports.
  CommandResult merged = grader("merge " + (dir_ / "out").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["students"], 11);
  EXPECT_EQ(summary["task"], "phong");
  EXPECT_EQ(summary["verdicts"]["timeout"], 1);
  const std::string index = slurp(dir_ / "out" / "index.html");
  EXPECT_NE(index.find("<a href=\"alice/report.html\">alice</a>"), std::string::npos);
  EXPECT_NE(index.find("<a href=\"binary/report.json\">binary</a>"), std::string::npos);
  EXPECT_EQ(grader("merge " + (dir_ / "nothing-here").string()).exit_code, 2);
  EXPECT_EQ(
      grader("grade phong " + root_.string() + " --out " + (dir_ / "x").string() + " --shard 3/3").exit_code,
      2);
  // Reports inside the class folder would be graded as a student next time: refused.
  CommandResult inside = grader("grade phong " + root_.string() + " --out " + (root_ / "results").string());
  EXPECT_EQ(inside.exit_code, 2);
  EXPECT_NE(inside.output.find("is inside the class folder"), std::string::npos) << inside.output;
  EXPECT_FALSE(fs::exists(root_ / "results"));
}

}  // namespace

namespace {

// The Gradescope autograder script, run against a folder laid out like /autograder.
TEST_F(GradeTest, TheGradescopeAutograderWritesResultsJson) {
  const fs::path autograder = dir_ / "autograder";
  fs::create_directories(autograder / "source" / "gradescope");
  fs::create_directories(autograder / "source" / "build" / "bin");
  fs::create_symlink(GRADER_BINARY, autograder / "source" / "build" / "bin" / "grader");
  fs::copy(fs::path(GRADER_SOURCE_DIR) / "gradescope" / "run_autograder", autograder / "run_autograder");
  std::ofstream(autograder / "source" / "gradescope" / "TASK") << "phong\n";
  fs::copy(kSamples / "mistake-diffuse-not-clamped", autograder / "submission");
  const std::string command =
      "AUTOGRADER_ROOT=" + autograder.string() + " " + (autograder / "run_autograder").string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  const nlohmann::json results = read_json(autograder / "results" / "results.json");
  EXPECT_DOUBLE_EQ(results["score"].get<double>(), 6.0);
  std::map<std::string, nlohmann::json> tests;
  for (const auto& t : results["tests"]) tests[t["name"]] = t;
  ASSERT_EQ(tests.size(), 3u);  // ambient, diffuse, specular; geometry is a gate with no points
  EXPECT_EQ(tests["diffuse"]["status"], "failed");
  EXPECT_DOUBLE_EQ(tests["diffuse"]["score"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(tests["diffuse"]["max_score"].get<double>(), 4.0);
  EXPECT_NE(tests["diffuse"]["output"].get<std::string>().find("max(dot(n, l), 0.0)"), std::string::npos);
  EXPECT_EQ(tests["ambient"]["status"], "passed");
  EXPECT_EQ(tests["ambient"]["visibility"], "visible");
  // A task that does not exist still leaves results that say what happened.
  std::ofstream(autograder / "source" / "gradescope" / "TASK", std::ios::trunc) << "no-such-task\n";
  ASSERT_EQ(std::system(command.c_str()), 0);
  const nlohmann::json broken = read_json(autograder / "results" / "results.json");
  EXPECT_EQ(broken["score"], 0);
  EXPECT_NE(broken["output"].get<std::string>().find("no such task"), std::string::npos) << broken.dump(2);
}

}  // namespace

namespace {

// The whole scenario in one run: a class of 200-odd generated submissions with endless
// loops, crashing workers and hostile folders; killed with -9 part way, then resumed.
TEST(GradeClass, TwoHundredSubmissionsSurviveAKillAndResumeWithNothingLost) {
  const fs::path dir = fs::temp_directory_path() / ("grader_class_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const fs::path root = dir / "class", out = dir / "out";
  fs::create_directories(root);
  std::map<std::string, std::string> expected;  // student -> verdict
  for (int copy = 0; copy < 7; ++copy) {
    for (const auto& sample : fs::directory_iterator(kSamples)) {
      const std::string student = "s" + std::to_string(copy) + "-" + sample.path().filename().string();
      fs::copy(sample.path(), root / student);
      std::ifstream in(sample.path() / "expect.toml");
      for (std::string line; std::getline(in, line);)
        if (line.rfind("verdict = \"", 0) == 0) expected[student] = line.substr(11, line.find('"', 11) - 11);
    }
  }
  for (int i = 0; i < 3; ++i) {
    fs::copy(fs::path(GRADER_SOURCE_DIR) / "tests/data/hostile/endless-loop",
             root / ("loop-" + std::to_string(i)));
    expected["loop-" + std::to_string(i)] = "timeout";
  }
  for (const char* student : {"crash-segv", "crash-abort"}) {
    fs::copy(kSamples / "reference", root / student);
    expected[student] = "crash";
  }
  fs::create_directories(root / "empty");
  expected["empty"] = "compile_error";
  fs::create_directories(root / "binary");
  std::ofstream(root / "binary" / "phong_vert.glsl", std::ios::binary) << std::string("\0\1\2\3", 4);
  std::ofstream(root / "binary" / "phong_frag.glsl", std::ios::binary) << std::string("\0\1\2\3", 4);
  expected["binary"] = "compile_error";
  ASSERT_GE(expected.size(), 200u);

  const std::string faults = "segv:crash-segv,abort:crash-abort";
  setenv("GRADER_FAULT_INJECTION", faults.c_str(), 1);
  const pid_t child = fork();
  if (child == 0) {
    execl(GRADER_BINARY, GRADER_BINARY, "grade", "phong", root.c_str(), "--out", out.c_str(), "--timeout",
          "3", "--gradescope", static_cast<char*>(nullptr));
    _exit(127);
  }
  auto reports = [&] {
    std::size_t n = 0;
    if (fs::exists(out))
      for (const auto& entry : fs::directory_iterator(out))
        n += fs::exists(entry.path() / "report.json") ? 1 : 0;
    return n;
  };
  for (int i = 0; i < 600 && reports() < 60; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::map<std::string, fs::file_time_type> before;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "report.json"))
      before[entry.path().filename().string()] = fs::last_write_time(entry.path() / "report.json");
  ASSERT_GE(before.size(), 60u);
  ASSERT_LT(before.size(), expected.size());

  CommandResult resumed =
      grader("grade phong " + root.string() + " --out " + out.string() + " --timeout 3 --gradescope",
             "GRADER_FAULT_INJECTION=" + faults);
  unsetenv("GRADER_FAULT_INJECTION");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  for (const auto& [student, time] : before)  // nothing graded twice
    EXPECT_EQ(fs::last_write_time(out / student / "report.json"), time) << student;
  for (const auto& [student, verdict] : expected) {  // nothing lost, every verdict right
    SCOPED_TRACE(student);
    ASSERT_TRUE(fs::exists(out / student / "report.json"));
    EXPECT_EQ(read_json(out / student / "report.json")["verdict"], verdict);
    // And Gradescope's results.json beside it, valid: a score and a test per scored term.
    const nlohmann::json results = read_json(out / student / "results.json");
    EXPECT_TRUE(results["score"].is_number());
    EXPECT_EQ(results["tests"].size(), 3u);
    for (const auto& test : results["tests"]) {
      EXPECT_TRUE(test["max_score"].is_number());
      EXPECT_TRUE(test["status"] == "passed" || test["status"] == "failed");
    }
  }
  const nlohmann::json summary = read_json(out / "summary.json");
  EXPECT_EQ(summary["students"].get<std::size_t>(), expected.size());
  EXPECT_EQ(summary["verdicts"]["timeout"], 3);
  EXPECT_EQ(summary["verdicts"]["crash"], 2);
  fs::remove_all(dir);
}

}  // namespace
