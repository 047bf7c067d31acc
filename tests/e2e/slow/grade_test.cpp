// `grader grade` over a class with hostile folders, crashing and hanging workers, a kill -9
// and a resume: every good submission's report is right and nothing is lost or graded twice.
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "e2e/command.h"
#include "report/markup.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace {

namespace fs = std::filesystem;

using grader::testing::CommandResult;
using grader::testing::read_json;

CommandResult grader(const std::string& arguments, const std::string& environment = "") {
  return grader::testing::run_grader(arguments, environment);
}

const fs::path kSamples = fs::path(GRADER_SOURCE_DIR) / "submissions" / "phong";

class GradeTest : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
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
    // A student folder that is a link: not followed, but the student gets a report saying so.
    fs::create_directory_symlink(kSamples / "reference", root_ / "linked-folder");
    // Not students: a hidden folder and what macOS's zip adds.
    fs::copy(kSamples / "reference", root_ / ".git");
    fs::copy(kSamples / "reference", root_ / "__MACOSX");
  }
  void copy(const std::string& sample, const std::string& student) {
    fs::copy(kSamples / sample, root_ / student);
  }
  nlohmann::json report(const std::string& student) {
    return read_json(dir_ / "out" / student / "report.json");
  }
  std::string all_reports() {
    std::string text;
    for (const auto& entry : fs::recursive_directory_iterator(dir_ / "out"))
      if (entry.is_regular_file()) text += read_file(entry.path());
    return text;
  }

  fs::path root_;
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
  // An empty folder holds no file at all: its own verdict, with what the folder does hold.
  EXPECT_EQ(report("empty")["verdict"], "missing_file");
  EXPECT_NE(report("empty")["diagnostics"][0]["message"].get<std::string>().find("is missing"), std::string::npos);
  for (const char* student : {"binary", "leak", "include", "huge"}) {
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
  const nlohmann::json linked = report("linked-folder");
  EXPECT_EQ(linked["verdict"], "compile_error");
  ASSERT_EQ(linked["diagnostics"].size(), 1u);
  EXPECT_NE(linked["diagnostics"][0]["message"].get<std::string>().find("is a link"), std::string::npos)
      << linked.dump(2);
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".git"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "__MACOSX"));

  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["students"], 12);
  EXPECT_EQ(summary["verdicts"]["pass"], 2);
  EXPECT_EQ(summary["verdicts"]["timeout"], 1);
  EXPECT_EQ(summary["verdicts"]["compile_error"], 6);
  EXPECT_EQ(summary["verdicts"]["missing_file"], 1);
  const std::string csv = read_file(dir_ / "out" / "summary.csv");
  EXPECT_EQ(csv.rfind("student,verdict,score,max_score,wrong_terms,findings\n", 0), 0u);
  EXPECT_NE(csv.find("bob,fail,6,10,diffuse,diffuse.not_clamped"), std::string::npos) << csv;
  const std::string junit = read_file(dir_ / "junit.xml");
  // A time limit is an error (the submission could not be judged), the other verdicts failures.
  EXPECT_NE(junit.find("tests=\"12\" failures=\"9\" errors=\"1\""), std::string::npos) << junit;
  // Each case takes the time its report says grading took.
  const auto alice = junit.find("name=\"alice\" time=\"");
  ASSERT_NE(alice, std::string::npos) << junit;
  const double alice_seconds = std::stod(junit.substr(alice + 19));
  EXPECT_GT(alice_seconds, 0) << junit;
  EXPECT_NEAR(alice_seconds, report("alice")["timing"]["seconds"].get<double>(), 0.0006) << junit;
  EXPECT_NE(junit.find("<error message=\"timeout submission.timeout\" type=\"timeout\">"), std::string::npos)
      << junit;
  // A failure's text says what is wrong and what to try, where CI systems show it.
  const auto bob = junit.find("<failure message=\"fail diffuse.not_clamped\" type=\"fail\">");
  ASSERT_NE(bob, std::string::npos) << junit;
  EXPECT_NE(junit.find("Try: ", bob), std::string::npos) << junit;
  // It validates against the rules of Jenkins' schema.
  const std::string xmllint = "xmllint --noout --schema " + std::string(GRADER_SOURCE_DIR) +
                              "/tests/data/junit/junit-jenkins.xsd " + (dir_ / "junit.xml").string() +
                              " 2>&1";
  EXPECT_EQ(std::system(xmllint.c_str()), 0) << junit;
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
    EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["students"], 12);
  }
}

// A student folder that is gone for a moment while its worker reads it (a sync tool, an
// instructor moving files) gets a report on what the worker saw; the next run grades that
// student again, because the report's inputs are the files as the worker read them, not as
// they were when the run started.
TEST_F(GradeTest, AResumeGradesAgainAStudentWhoseFolderWasGoneWhileItWasRead) {
  const std::string command =
      "grade phong " + root_.string() + " --out " + (dir_ / "out").string() + " --timeout 8 --no-html";
  CommandResult first = grader(command, "GRADER_FAULT_INJECTION=vanish:bob");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  ASSERT_TRUE(fs::is_directory(root_ / "bob")) << "the fault puts the folder back";
  EXPECT_EQ(report("bob")["verdict"], "missing_file") << report("bob").dump(2);
  CommandResult second = grader(command);
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("resuming: 11 of 12 already graded"), std::string::npos) << second.output;
  EXPECT_EQ(report("bob")["verdict"], "fail") << report("bob").dump(2);
  EXPECT_EQ(report("bob")["terms"]["diffuse"]["status"], "wrong");
}

// A disk that fills up while the class is graded: the first report that cannot be written
// stops the run with the reason ("No space left on device"), nothing is shown as graded that
// has no report, and once there is room the same command grades exactly the rest. An --out
// that cannot be written at all is refused before anyone is graded. (A small tmpfs stands in
// for the full disk; mounting one needs root, as CI and the fresh machine run.)
TEST_F(GradeTest, AFullDiskStopsTheRunWithTheReasonAndTheClassResumes) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small file system needs root";
  const fs::path out = dir_ / "small-disk";
  fs::create_directories(out);
  ASSERT_EQ(std::system(("mount -t tmpfs -o size=24k tmpfs " + out.string()).c_str()), 0);
  struct Unmount {
    fs::path at;
    ~Unmount() { [[maybe_unused]] int rc = std::system(("umount " + at.string()).c_str()); }
  } unmount{out};
  const std::string command =
      "grade phong " + root_.string() + " --out " + out.string() + " --timeout 8 --no-html --workers 2";
  CommandResult full = grader(command);
  EXPECT_EQ(full.exit_code, 2) << full.output;
  EXPECT_NE(full.output.find("No space left on device"), std::string::npos) << full.output;
  EXPECT_NE(full.output.find("run the same command again"), std::string::npos) << full.output;
  EXPECT_EQ(full.output.find("summary"), std::string::npos) << "no summary of a class half graded\n"
                                                            << full.output;
  std::size_t written = 0;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "report.json")) {
      ++written;
      EXPECT_NO_THROW(read_json(entry.path() / "report.json")) << entry.path();  // never half-written
    }
  EXPECT_LT(written, 12u) << full.output;

  ASSERT_EQ(std::system(("mount -o remount,size=8m " + out.string()).c_str()), 0);
  CommandResult resumed = grader(command);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  if (written > 0) {
    EXPECT_NE(resumed.output.find("resuming: " + std::to_string(written) + " of 12"), std::string::npos)
        << resumed.output;
  }
  EXPECT_EQ(read_json(out / "summary.json")["students"], 12);
  EXPECT_EQ(read_json(out / "bob" / "report.json")["terms"]["diffuse"]["status"], "wrong");

  // Read-only: refused at once, nothing graded.
  ASSERT_EQ(std::system(("mount -o remount,ro " + out.string()).c_str()), 0);
  CommandResult read_only = grader("grade phong " + root_.string() + " --out " + (out / "new").string());
  EXPECT_EQ(read_only.exit_code, 2) << read_only.output;
  EXPECT_NE(read_only.output.find("Read-only file system"), std::string::npos) << read_only.output;
}

// A student folder named like a file grade writes for the class in --out (summary.json,
// index.html, a shard's summary.3.csv) would stand where it is written: refused before grading.
TEST_F(GradeTest, AStudentFolderNamedLikeAClassFileIsRefusedBeforeGrading) {
  for (const char* name : {"summary.json", "index.html", "summary.3.csv"}) {
    SCOPED_TRACE(name);
    fs::remove_all(dir_ / "small");
    fs::create_directories(dir_ / "small");
    fs::copy(kSamples / "reference", dir_ / "small" / name);
    CommandResult r =
        grader("grade phong " + (dir_ / "small").string() + " --out " + (dir_ / "out").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(std::string("named '") + name + "'"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "out" / name / "report.json"));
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
  EXPECT_EQ(read_json(dir_ / "out" / "summary.json")["students"], 12);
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
  ASSERT_LT(before.size(), 12u);
  // No half-written file under its own name: every file is written to a temporary and renamed.
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename();
    if (name.find(".tmp") != std::string::npos) continue;  // the resume clears these
    EXPECT_TRUE(name == "report.json" || name == "report.html" || entry.path().extension() == ".png" ||
                name.ends_with("_pixels.js"))
        << entry.path();
    if (name == "report.json") {
      EXPECT_NO_THROW(read_json(entry.path())) << entry.path();
    }
  }

  CommandResult resumed = grader("grade phong " + root_.string() + " --out " + out.string() + " --timeout 4");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: " + std::to_string(before.size()) + " of 12"), std::string::npos)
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
    EXPECT_EQ(read_file(entry.path() / "report.html"), read_file(out / student / "report.html")) << student;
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
  EXPECT_EQ(WEXITSTATUS(status), 130);  // 128 + SIGINT: interrupted, not a failure of the grader
  std::size_t done = 0;
  for (const auto& entry : fs::directory_iterator(out))
    if (fs::exists(entry.path() / "report.json")) ++done;
  EXPECT_GT(done, 0u);
  EXPECT_LT(done, 12u);
  CommandResult resumed = grader("grade phong " + root_.string() + " --out " + out.string() + " --timeout 4");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: " + std::to_string(done) + " of 12"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(read_json(out / "summary.json")["students"], 12);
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
      EXPECT_EQ(read_file(file.path()), read_file(dir_ / "three" / fs::relative(file.path(), dir_ / "one")))
          << file.path();
    }
  }
  EXPECT_TRUE(fs::exists(dir_ / "one" / "bob" / "report.html"));
  EXPECT_EQ(read_file(dir_ / "one" / "summary.csv"), read_file(dir_ / "three" / "summary.csv"));
  EXPECT_EQ(read_file(dir_ / "one" / "index.html"), read_file(dir_ / "three" / "index.html"));
}

TEST_F(GradeTest, ShardsSplitTheClassAndTogetherCoverIt) {
  std::size_t total = 0;
  for (int k = 0; k < 3; ++k) {
    // One shard without pages, as a machine with no need of them would run it. The time limit
    // leaves a loaded machine (ctest -j) room for every good submission: only the endless loop
    // may time out. A worker's start-up does not count towards it.
    CommandResult r =
        grader("grade phong " + root_.string() + " --out " + (dir_ / "out").string() +
               " --timeout 8 --shard " + std::to_string(k) + "/3" + (k == 1 ? " --no-html" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const nlohmann::json part = read_json(dir_ / "out" / ("summary." + std::to_string(k) + ".json"));
    total += part["students"].get<std::size_t>();
    EXPECT_EQ(part["shard"], nlohmann::json({{"index", k}, {"count", 3}}));
    if (k == 0) {
      // Until every shard has finished, merge refuses to build a summary of part of the class.
      CommandResult early = grader("merge " + (dir_ / "out").string());
      EXPECT_EQ(early.exit_code, 2) << early.output;
      EXPECT_NE(early.output.find("shards 1/3, 2/3 have not finished"), std::string::npos) << early.output;
      EXPECT_FALSE(fs::exists(dir_ / "out" / "summary.json"));
    }
  }
  EXPECT_EQ(total, 12u);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "index.html"));  // a shard knows only its part of the class
  // Sorted: alice binary bob chloé... ; shard 1 holds the second, fifth, ... student.
  EXPECT_TRUE(fs::exists(dir_ / "out" / "alice" / "report.html"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "binary" / "report.html"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "binary" / "report.json"));
  // The merge step builds the class summary from the shards' reports.
  CommandResult merged = grader("merge " + (dir_ / "out").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  const nlohmann::json summary = read_json(dir_ / "out" / "summary.json");
  EXPECT_EQ(summary["students"], 12);
  EXPECT_EQ(summary["task"], "phong");
  EXPECT_EQ(summary["verdicts"]["timeout"], 1) << summary.dump(2);
  const std::string index = read_file(dir_ / "out" / "index.html");
  EXPECT_NE(index.find("<a href=\"alice/report.html\">alice</a>"), std::string::npos);
  EXPECT_NE(index.find("<a href=\"binary/report.json\">binary</a>"), std::string::npos);
  // A report lost from a shard (a disk that was not shared, a student removed by hand) is noticed.
  fs::remove(dir_ / "out" / "bob" / "report.json");
  CommandResult lost = grader("merge " + (dir_ / "out").string());
  EXPECT_EQ(lost.exit_code, 2) << lost.output;
  EXPECT_NE(lost.output.find("the shards graded 12 students"), std::string::npos) << lost.output;
  EXPECT_EQ(grader("merge " + (dir_ / "nothing-here").string()).exit_code, 2);
  EXPECT_EQ(
      grader("grade phong " + root_.string() + " --out " + (dir_ / "x").string() + " --shard 3/3").exit_code,
      2);
  for (const char* junk : {"1/3junk", "1/", "/3", "1/3/5", "2/1", "1.5/3"}) {
    CommandResult bad = grader("grade phong " + root_.string() + " --out " + (dir_ / "x").string() +
                               " --shard '" + junk + "'");
    EXPECT_EQ(bad.exit_code, 2) << junk;
    EXPECT_NE(bad.output.find("--shard takes K/N"), std::string::npos) << junk << ": " << bad.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "x"));
  // Reports inside the class folder would be graded as a student next time: refused.
  CommandResult inside = grader("grade phong " + root_.string() + " --out " + (root_ / "results").string());
  EXPECT_EQ(inside.exit_code, 2);
  EXPECT_NE(inside.output.find("is inside the class folder"), std::string::npos) << inside.output;
  EXPECT_FALSE(fs::exists(root_ / "results"));
}

}  // namespace

namespace {

// The Gradescope package as gradescope/README.md says to build it (gradescope/make-zip),
// unpacked as Gradescope does (the zip into /autograder/source, source/run_autograder copied to
// /autograder/run_autograder), in a folder laid out like /autograder. The portable bundle that
// scripts/bundle builds is stood in for by this build installed as one (the same components).
TEST_F(GradeTest, TheGradescopePackageBuiltAsDocumentedInstallsAndWritesResultsJson) {
  const fs::path autograder = dir_ / "autograder", zip = dir_ / "autograder.zip", bundle = dir_ / "bundle";
  const std::string readme = read_file(fs::path(GRADER_SOURCE_DIR) / "gradescope" / "README.md");
  ASSERT_NE(readme.find("`gradescope/make-zip autograder.zip`"), std::string::npos)
      << "the README no longer documents the command this test runs";
  for (const char* component : {"grader", "data"})
    ASSERT_EQ(std::system((std::string(CMAKE_COMMAND) + " --install " + GRADER_BUILD_DIR + " --prefix " +
                           bundle.string() + " --component " + component + " > /dev/null")
                              .c_str()),
              0);
  ASSERT_EQ(std::system(("cd " + dir_.string() + " && " + GRADER_SOURCE_DIR + "/gradescope/make-zip " +
                         zip.string() + " --bundle " + bundle.string() + " > /dev/null")
                            .c_str()),
            0);
  fs::create_directories(autograder / "source");
  ASSERT_EQ(
      std::system(("cd " + (autograder / "source").string() + " && cmake -E tar xf " + zip.string()).c_str()),
      0);
  const fs::path source = autograder / "source";
  ASSERT_TRUE(fs::exists(source / "setup.sh"));
  ASSERT_TRUE(fs::exists(source / "run_autograder"));
  EXPECT_TRUE(fs::exists(source / "grader" / "bin" / "grader"));
  EXPECT_TRUE(fs::exists(source / "grader" / "share" / "shader-grader" / "tasks" / "phong" / "task.toml"));
  EXPECT_FALSE(fs::exists(source / "source")) << "the zip must not nest the repository";
  EXPECT_FALSE(fs::exists(source / "build")) << "no build folder in the zip";
  // setup.sh finds everything from where Gradescope puts it.
  const std::string setup_check = "AUTOGRADER_ROOT=" + autograder.string() + " bash " +
                                  (source / "setup.sh").string() + " --check > /dev/null";
  ASSERT_EQ(std::system(setup_check.c_str()), 0);
  // It installs only Mesa's run-time packages, on either Ubuntu the README names.
  const std::string setup = read_file(source / "setup.sh");
  EXPECT_NE(setup.find("libegl1 libegl-mesa0 libgl1-mesa-dri;"), std::string::npos);
  EXPECT_EQ(setup.find("libosmesa6"), std::string::npos) << "OSMesa is optional, and gone from newer Mesa";
  EXPECT_EQ(setup.find("setup-deps"), std::string::npos) << "setup.sh must not build";
  EXPECT_NE(readme.find("Ubuntu 22.04"), std::string::npos);

  fs::copy(source / "run_autograder", autograder / "run_autograder");
  std::ofstream(source / "gradescope" / "TASK", std::ios::trunc) << "phong\n";
  // Uploaded in a folder of its own, as students often do.
  fs::create_directories(autograder / "submission");
  fs::copy(kSamples / "mistake-diffuse-not-clamped", autograder / "submission" / "hw3");
  const std::string command =
      "AUTOGRADER_ROOT=" + autograder.string() + " " + (autograder / "run_autograder").string();
  ASSERT_EQ(std::system(command.c_str()), 0);
  const nlohmann::json results = read_json(autograder / "results" / "results.json");
  EXPECT_DOUBLE_EQ(results["score"].get<double>(), 6.0);
  std::map<std::string, nlohmann::json> tests;
  double max_total = 0, total = 0;
  for (const auto& t : results["tests"]) {
    tests[t["name"]] = t;
    max_total += t["max_score"].get<double>();
    total += t["score"].get<double>();
  }
  ASSERT_EQ(tests.size(), 3u);  // ambient, diffuse, specular; geometry is a gate with no points
  EXPECT_DOUBLE_EQ(max_total, 10.0);
  EXPECT_DOUBLE_EQ(total, 6.0);
  EXPECT_EQ(tests["diffuse"]["status"], "failed");
  EXPECT_DOUBLE_EQ(tests["diffuse"]["score"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(tests["diffuse"]["max_score"].get<double>(), 4.0);
  EXPECT_NE(tests["diffuse"]["output"].get<std::string>().find("max(dot(n, l), 0.0)"), std::string::npos);
  EXPECT_EQ(tests["ambient"]["status"], "passed");
  EXPECT_EQ(tests["ambient"]["visibility"], "visible");

  // A wrong geometry, which scores nothing of its own: its words are in the overall output.
  fs::remove_all(autograder / "submission");
  fs::copy(kSamples / "mistake-no-projection", autograder / "submission");
  ASSERT_EQ(std::system(command.c_str()), 0);
  const nlohmann::json geometry = read_json(autograder / "results" / "results.json");
  EXPECT_NE(geometry["output"].get<std::string>().find("projection matrix"), std::string::npos)
      << geometry.dump(2);

  // A grader that cannot do its job still leaves valid results that say what happened, even
  // when its error message holds control characters and bytes that are not UTF-8.
  std::ofstream(source / "gradescope" / "TASK", std::ios::trunc) << "no-such-task\x01\x1b[31m\xff\n";
  ASSERT_EQ(std::system(command.c_str()), 0);
  nlohmann::json broken;
  ASSERT_NO_THROW(broken = read_json(autograder / "results" / "results.json"))
      << read_file(autograder / "results" / "results.json");
  EXPECT_EQ(broken["score"], 0);
  EXPECT_NE(broken["output"].get<std::string>().find("no such task"), std::string::npos) << broken.dump(2);
}

}  // namespace

namespace {

// PrairieLearn's external grading as prairielearn/README.md sets it up: the entrypoint run in a
// folder laid out like /grade, the task named in tests/TASK. The installed grader is stood in
// for by this build's binary (scripts/try-package runs the installed one).
TEST_F(GradeTest, ThePrairieLearnEntrypointWritesResultsJsonInTheGradeLayout) {
  const std::string entrypoint = std::string(GRADER_SOURCE_DIR) + "/prairielearn/run.sh";
  auto job = [&](const std::string& name, const fs::path& submission, const std::string& task) {
    const fs::path root = dir_ / name;
    fs::create_directories(root / "tests");
    fs::copy(submission, root / "student");
    if (!task.empty()) std::ofstream(root / "tests" / "TASK") << task << "\n";
    const std::string command = "GRADE_ROOT=" + root.string() + " GRADER=" + GRADER_BINARY + " " + entrypoint;
    EXPECT_EQ(std::system(command.c_str()), 0);
    return read_json(root / "results" / "results.json");
  };
  const nlohmann::json pass = job("pass", kSamples / "reference", "phong");
  EXPECT_TRUE(pass["gradable"].get<bool>());
  EXPECT_DOUBLE_EQ(pass["score"].get<double>(), 1.0);

  const nlohmann::json fail = job("fail", kSamples / "mistake-diffuse-not-clamped", "phong");
  EXPECT_TRUE(fail["gradable"].get<bool>());
  EXPECT_DOUBLE_EQ(fail["score"].get<double>(), 0.6);
  std::map<std::string, nlohmann::json> tests;
  for (const auto& t : fail["tests"]) tests[t["name"]] = t;
  ASSERT_EQ(tests.size(), 3u);
  EXPECT_DOUBLE_EQ(tests["diffuse"]["points"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(tests["diffuse"]["max_points"].get<double>(), 4.0);
  EXPECT_NE(tests["diffuse"]["message"].get<std::string>().find("max(dot(n, l), 0.0)"), std::string::npos);
  // The picture of where it differs, and the two it compares, as data URIs under 1 MB in all.
  ASSERT_EQ(fail["images"].size(), 3u) << fail.dump(2).substr(0, 2000);
  EXPECT_EQ(fail["images"][0]["url"].get<std::string>().rfind("data:image/png;base64,iVBORw0KGgo", 0), 0u);
  EXPECT_NE(fail["images"][0]["label"].get<std::string>().find("diffuse"), std::string::npos);
  EXPECT_LT(read_file(dir_ / "fail" / "results" / "results.json").size(), 1000u * 1000u);

  // A compile error: not gradable, and says where.
  const nlohmann::json broken =
      job("broken", fs::path(GRADER_SOURCE_DIR) / "submissions" / "phong" / "compile-error-typo", "phong");
  EXPECT_FALSE(broken["gradable"].get<bool>());
  ASSERT_FALSE(broken["format_errors"].empty());
  EXPECT_NE(broken["format_errors"][0].get<std::string>().find("phong_vert.glsl:19:"), std::string::npos)
      << broken.dump(2);

  // A question set up wrong, or a grader that cannot run: still valid results, not gradable.
  for (const auto& [name, task] :
       {std::pair{"no-task", std::string()}, {"bad-task", std::string("nope\x01\xff")}}) {
    const nlohmann::json j = job(name, kSamples / "reference", task);
    EXPECT_FALSE(j["gradable"].get<bool>()) << j.dump(2);
    EXPECT_NE(j["format_errors"][0].get<std::string>().find("could not grade"), std::string::npos);
  }
}

}  // namespace

namespace {

// A small class of good submissions: alice passes, bob fails on diffuse, erin passes.
fs::path small_class(const fs::path& root) {
  fs::create_directories(root);
  fs::copy(kSamples / "reference", root / "alice");
  fs::copy(kSamples / "mistake-diffuse-not-clamped", root / "bob");
  fs::copy(kSamples / "correct-manual-reflect", root / "erin");
  return root;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST_F(GradeTest, OddTextAndFolderNamesGetAClearReportAndTheRunFinishes) {
  const fs::path odd = dir_ / "odd", out = dir_ / "odd-out";
  const std::string vert = read_file(kSamples / "reference" / "phong_vert.glsl"),
                    frag = read_file(kSamples / "reference" / "phong_frag.glsl");
  auto student = [&](const std::string& name, const std::string& fragment) {
    fs::create_directories(odd / name);
    std::ofstream(odd / name / "phong_vert.glsl", std::ios::binary) << vert;
    if (!fragment.empty()) std::ofstream(odd / name / "phong_frag.glsl", std::ios::binary) << fragment;
  };
  student("x\xff", frag);  // a folder name that is not UTF-8, and a correct submission
  ASSERT_NE(frag.find("vec3 ambient = uKa * uLightAmbient;"), std::string::npos);
  student("accent", replaced(frag, "vec3 ambient = uKa", "vec3 ambient = \xc3\xa9 + uKa"));
  student("smart-quote", replaced(frag, "vec3 ambient = uKa", "vec3 ambient = \xe2\x80\x9cuKa"));
  student("bom", "\xef\xbb\xbf" + frag);
  student("latin1", replaced(frag, "// Phong lighting", "// Phong lighting, caf\xe9"));
  // Outside a comment, but on a preprocessor line: glslang reads it and quotes one byte of it.
  student("directive",
          replaced(replaced(frag, "\nin vec3 vPosition;", "\n#define AMB caf\xc3\xa9\nin vec3 vPosition;"),
                   "vec3 ambient = uKa * uLightAmbient;", "vec3 ambient = AMB;"));
  student("fifo", "");
  ASSERT_EQ(mkfifo((odd / "fifo" / "phong_frag.glsl").c_str(), 0644), 0);
  student("linked-dir", "");
  fs::create_directories(dir_ / "secretdir");
  std::ofstream(dir_ / "secretdir" / "phong_frag.glsl") << "THE-SECRET-ANSWER-42";
  fs::create_directory_symlink(dir_ / "secretdir", odd / "linked-dir" / "d");
  fs::create_symlink("d/phong_frag.glsl", odd / "linked-dir" / "phong_frag.glsl");

  CommandResult r =
      grader("grade phong " + odd.string() + " --out " + out.string() + " --workers 2 --timeout 20");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  auto report = [&](const std::string& name) { return read_json(out / name / "report.json"); };
  auto first_message = [&](const std::string& name) {
    const nlohmann::json j = report(name);
    EXPECT_EQ(j["verdict"], "compile_error") << name;
    return j["diagnostics"].empty() ? std::string() : j["diagnostics"][0]["message"].get<std::string>();
  };
  EXPECT_EQ(report("x\xff")["verdict"], "pass");
  EXPECT_EQ(report("x\xff")["submission"], "x\xef\xbf\xbd");
  EXPECT_NE(first_message("accent").find("the character '\xc3\xa9'"), std::string::npos);
  EXPECT_EQ(report("accent")["diagnostics"][0]["line"], 46);
  EXPECT_NE(first_message("smart-quote").find("'\xe2\x80\x9c'"), std::string::npos);
  EXPECT_NE(first_message("bom").find("byte-order mark"), std::string::npos);
  EXPECT_NE(first_message("latin1").find("not UTF-8"), std::string::npos);
  EXPECT_FALSE(first_message("directive").empty());
  EXPECT_NE(first_message("fifo").find("not a regular file"), std::string::npos);
  EXPECT_NE(first_message("linked-dir").find("outside the submission folder"), std::string::npos);
  EXPECT_EQ(read_json(out / "summary.json")["students"], 8);
  // Every file written is valid UTF-8, and not a byte of the file behind the link is in any.
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (!entry.is_regular_file() || entry.path().extension() == ".png") continue;
    const std::string text = read_file(entry.path());
    EXPECT_EQ(grader::report::valid_utf8(text), text) << entry.path();
    EXPECT_EQ(text.find("THE-SECRET-ANSWER-42"), std::string::npos) << entry.path();
  }
  // Run again: everything is kept, nothing dies on the odd name.
  CommandResult again = grader("grade phong " + odd.string() + " --out " + out.string() + " --timeout 20");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming: 8 of 8 already graded"), std::string::npos) << again.output;
  // `check` on its own: the student's error, exit 1, with file, line and the character.
  CommandResult accent = grader("check phong " + (odd / "accent").string());
  EXPECT_EQ(accent.exit_code, 1) << accent.output;
  EXPECT_NE(accent.output.find("phong_frag.glsl:46:"), std::string::npos) << accent.output;
  CommandResult directive = grader("check phong " + (odd / "directive").string() + " --json -");
  EXPECT_EQ(directive.exit_code, 1) << directive.output;
  EXPECT_TRUE(nlohmann::json::accept(directive.output)) << directive.output;
}

TEST_F(GradeTest, ReportsForAnotherTaskAreRefusedAndChangedSubmissionsAreGradedAgain) {
  const fs::path root = small_class(dir_ / "small"), out = dir_ / "small-out";
  ASSERT_EQ(grader("grade phong " + root.string() + " --out " + out.string() + " --timeout 20").exit_code, 0);
  auto stamp = [&](const std::string& s) { return fs::last_write_time(out / s / "report.json"); };
  const auto alice = stamp("alice"), bob = stamp("bob"), erin = stamp("erin");
  const nlohmann::json inputs = read_json(out / "alice" / "report.json")["inputs"];
  EXPECT_EQ(inputs["task"].get<std::string>().size(), 32u) << inputs;  // 128-bit hex digests
  EXPECT_EQ(inputs["submission"].get<std::string>().size(), 32u) << inputs;
  EXPECT_NE(inputs["submission"], read_json(out / "bob" / "report.json")["inputs"]["submission"]);

  // Another task into the same folder: refused before anything is written.
  CommandResult other = grader("grade diffuse " + root.string() + " --out " + out.string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("holds reports for task 'phong'"), std::string::npos) << other.output;
  EXPECT_EQ(stamp("alice"), alice);
  EXPECT_EQ(read_json(out / "summary.json")["task"], "phong");

  // bob submits again; alice's report comes from an older grader that wrote no inputs.
  std::ofstream(root / "bob" / "phong_frag.glsl", std::ios::app) << "\n// submitted again\n";
  nlohmann::json old = read_json(out / "alice" / "report.json");
  old.erase("inputs");
  std::ofstream(out / "alice" / "report.json", std::ios::trunc) << old.dump(2) << "\n";
  const auto alice_old = stamp("alice");
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  CommandResult again = grader("grade phong " + root.string() + " --out " + out.string() + " --timeout 20");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming: 1 of 3 already graded; 2 graded again"), std::string::npos)
      << again.output;
  EXPECT_NE(stamp("bob"), bob);
  EXPECT_NE(stamp("alice"), alice_old);
  EXPECT_EQ(stamp("erin"), erin);
  EXPECT_EQ(read_json(out / "bob" / "report.json")["verdict"], "fail");
  EXPECT_TRUE(read_json(out / "alice" / "report.json").contains("inputs"));
}

// Runs `grader ARGS...` with its standard error on a pipe the test reads.
struct Running {
  pid_t pid = -1;
  int err = -1;
  std::string stderr_text;
  bool wait_for(const std::string& text, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (stderr_text.find(text) == std::string::npos) {
      if (std::chrono::steady_clock::now() > end) return false;
      pollfd fd{err, POLLIN, 0};
      if (poll(&fd, 1, 50) > 0) {
        char chunk[512];
        const ssize_t n = read(err, chunk, sizeof chunk);
        if (n <= 0) return stderr_text.find(text) != std::string::npos;
        stderr_text.append(chunk, static_cast<std::size_t>(n));
      }
    }
    return true;
  }
};

Running start(const std::vector<std::string>& args) {
  int pipe_fds[2];
  EXPECT_EQ(pipe(pipe_fds), 0);
  Running r;
  r.pid = fork();
  if (r.pid == 0) {
    dup2(pipe_fds[1], STDERR_FILENO);
    close(pipe_fds[0]);
    std::vector<char*> argv{const_cast<char*>(GRADER_BINARY)};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(GRADER_BINARY, argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  r.err = pipe_fds[0];
  return r;
}

TEST_F(GradeTest, ASecondCtrlCStopsAtOnceAndTheResumeGradesWhatWasInFlight) {
  const fs::path root = dir_ / "ctrlc", out = dir_ / "ctrlc-out";
  fs::create_directories(root);
  fs::copy(kSamples / "reference", root / "alice");
  fs::copy(fs::path(GRADER_SOURCE_DIR) / "tests/data/hostile/endless-loop", root / "loop");
  Running run =
      start({"grade", "phong", root.string(), "--out", out.string(), "--workers", "1", "--timeout", "60"});
  // alice first, then the endless loop, which holds the only worker until its 60 s run out.
  for (int i = 0; i < 600 && !fs::exists(out / "alice" / "report.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(out / "alice" / "report.json"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the loop is in flight now
  kill(run.pid, SIGINT);
  EXPECT_TRUE(run.wait_for("stopping after the 1 submission in flight; Ctrl-C again to stop now", 10))
      << run.stderr_text;
  const auto second = std::chrono::steady_clock::now();
  kill(run.pid, SIGINT);
  int status = 0;
  waitpid(run.pid, &status, 0);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - second).count();
  run.wait_for("\x01", 0.5);  // the rest of its standard error
  close(run.err);
  EXPECT_LT(took, 5.0) << "the second Ctrl-C must not wait for the endless loop's 60 s";
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_NE(run.stderr_text.find("stopped at once"), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(out / "loop" / "report.json"));
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  CommandResult resumed = grader("grade phong " + root.string() + " --out " + out.string() + " --timeout 2");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming: 1 of 2"), std::string::npos) << resumed.output;
  EXPECT_EQ(read_json(out / "loop" / "report.json")["verdict"], "timeout");
}

TEST_F(GradeTest, TheTimeLimitStartsWhenTheWorkerIsReadyNotWhenItStarts) {
  // Every worker takes 4 s to start, longer than the 2.5 s a submission may take: no one may
  // time out for it, not even the first student of each fresh worker.
  const fs::path root = small_class(dir_ / "slow"), out = dir_ / "slow-out";
  CommandResult r = grader(
      "grade phong " + root.string() + " --out " + out.string() + " --timeout 2.5 --workers 1 --no-html",
      "GRADER_FAULT_INJECTION=slow-start:4");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(out / "alice" / "report.json")["verdict"], "pass");
  EXPECT_EQ(read_json(out / "bob" / "report.json")["verdict"], "fail");
  EXPECT_EQ(read_json(out / "erin" / "report.json")["verdict"], "pass");
}

TEST_F(GradeTest, EveryWorkerHasAMemoryLimitByDefault) {
  const fs::path root = small_class(dir_ / "memory"), out = dir_ / "memory-out";
  CommandResult r =
      grader("grade phong " + root.string() + " --out " + out.string() + " --timeout 30 --no-html",
             "GRADER_FAULT_INJECTION=oom:bob");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json bob = read_json(out / "bob" / "report.json");
  EXPECT_EQ(bob["verdict"], "crash");
  EXPECT_NE(bob["findings"][0]["message"].get<std::string>().find("memory limit of 4096 MB"),
            std::string::npos)
      << bob.dump(2);
  EXPECT_EQ(read_json(out / "alice" / "report.json")["verdict"], "pass");
  for (const char* command : {"grade", "check"}) {
    const CommandResult help = grader(std::string(command) + " --help");
    EXPECT_NE(help.output.find("--memory-mb"), std::string::npos) << help.output;
    EXPECT_NE(help.output.find("4096"), std::string::npos) << help.output;
  }
}

}  // namespace

namespace {

// The whole scenario in one run: a class of 200-odd generated submissions with endless
// loops, crashing workers and hostile folders; killed with -9 part way, then resumed.
TEST(GradeClass, TwoHundredSubmissionsSurviveAKillAndResumeWithNothingLost) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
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
  expected["empty"] = "missing_file";
  fs::create_directories(root / "binary");
  std::ofstream(root / "binary" / "phong_vert.glsl", std::ios::binary) << std::string("\0\1\2\3", 4);
  std::ofstream(root / "binary" / "phong_frag.glsl", std::ios::binary) << std::string("\0\1\2\3", 4);
  expected["binary"] = "compile_error";
  ASSERT_GE(expected.size(), 200u);

  const std::string faults = "segv:crash-segv,abort:crash-abort";
  setenv("GRADER_FAULT_INJECTION", faults.c_str(), 1);
  const pid_t child = fork();
  if (child == 0) {
    // 6 s: long enough that a correct submission on a fresh worker never reaches it on a loaded
    // two-core machine (at 3 s one did, once in a run beside two builds), short for the loops.
    execl(GRADER_BINARY, GRADER_BINARY, "grade", "phong", root.c_str(), "--out", out.c_str(), "--timeout",
          "6", "--gradescope", static_cast<char*>(nullptr));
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
      grader("grade phong " + root.string() + " --out " + out.string() + " --timeout 6 --gradescope",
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
}

}  // namespace
