// The command line as a person uses it: exit codes (docs/report.md section 2), the JSON file,
// and the terminal summary.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "e2e/command.h"
#include "grader/grader.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace {

namespace fs = std::filesystem;

using grader::testing::CommandResult;
using grader::testing::read_json;

CommandResult run(const std::string& arguments, const std::string& environment = "") {
  return grader::testing::run_grader(arguments, environment);
}

std::string sample(const std::string& task, const std::string& name) {
  return std::string(GRADER_SOURCE_DIR) + "/submissions/" + task + "/" + name;
}

class CliTest : public grader::support::TempFolderTest {
 protected:
};

TEST_F(CliTest, UnclampedDiffuseFailsWithOnlyDiffuseWrong) {
  const fs::path json = dir_ / "report.json";
  CommandResult r =
      run("check phong " + sample("phong", "mistake-diffuse-not-clamped") + " --json " + json.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json report = read_json(json);
  EXPECT_EQ(report["task"], "phong");
  EXPECT_EQ(report["verdict"], "fail");
  EXPECT_EQ(report["terms"]["diffuse"]["status"], "wrong");
  EXPECT_EQ(report["terms"]["ambient"]["status"], "ok");
  EXPECT_EQ(report["terms"]["specular"]["status"], "ok");
  bool diffuse_finding = false;
  for (const auto& f : report["findings"])
    if (f["term"] == "diffuse" && (f["code"] == "diffuse.negative" || f["code"] == "diffuse.not_clamped")) {
      diffuse_finding = true;
      EXPECT_TRUE(f.contains("pixel"));
      EXPECT_TRUE(f.contains("expected"));
      EXPECT_TRUE(f.contains("actual"));
      EXPECT_NE(f["hint"].get<std::string>().find("max(dot(n, l), 0.0)"), std::string::npos);
    }
  EXPECT_TRUE(diffuse_finding) << report.dump(2);
  EXPECT_NE(r.output.find("diffuse"), std::string::npos);
}

TEST_F(CliTest, CorrectFormulationPassesWithExitZero) {
  CommandResult r = run("check phong " + sample("phong", "correct-manual-reflect"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pass"), std::string::npos);
}

TEST_F(CliTest, SyntaxErrorGivesCompileErrorWithFileAndLine) {
  const fs::path json = dir_ / "report.json";
  CommandResult r = run("check phong " + sample("phong", "compile-error-typo") + " --json " + json.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json report = read_json(json);
  EXPECT_EQ(report["verdict"], "compile_error");
  ASSERT_FALSE(report["diagnostics"].empty());
  EXPECT_EQ(report["diagnostics"][0]["file"], "phong_vert.glsl");
  EXPECT_EQ(report["diagnostics"][0]["line"], 19);
  // Editors jump to "file:line:column: error:", the file as the command line gave it.
  EXPECT_NE(r.output.find(sample("phong", "compile-error-typo") + "/phong_vert.glsl:19:"), std::string::npos)
      << r.output;
}

TEST_F(CliTest, ExplicitFilesWorkLikeAFolder) {
  const std::string folder = sample("phong", "mistake-specular-not-gated");
  const fs::path json = dir_ / "report.json";
  CommandResult r = run("check phong --vert " + folder + "/phong_vert.glsl --frag " + folder +
                        "/phong_frag.glsl --json " + json.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_EQ(read_json(json)["terms"]["specular"]["status"], "wrong");
}

TEST_F(CliTest, OsmesaBackendGivesTheSameVerdict) {
  const fs::path json = dir_ / "report.json";
  CommandResult r = run("check diffuse " + sample("diffuse", "mistake-normal-not-renormalized") +
                        " --backend osmesa --json " + json.string());
  // OSMesa is optional (docs/platform.md section 2); tests/e2e/install_test.cpp checks its absence.
  if (r.exit_code == 2 && r.output.find("which is not installed here") != std::string::npos)
    GTEST_SKIP() << "libOSMesa is not installed here (Debian package libosmesa6)";
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json report = read_json(json);
  EXPECT_EQ(report["terms"]["diffuse"]["status"], "wrong");
  EXPECT_NE(report["renderer"].get<std::string>().find("osmesa"), std::string::npos);
}

TEST_F(CliTest, OutWritesTheReportsAndPicturesOfEveryPass) {
  CommandResult r = run("check ambient " + sample("ambient", "reference") + " --out " + dir_.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("report with pictures: " + (dir_ / "report.html").string()), std::string::npos);
  EXPECT_TRUE(fs::exists(dir_ / "report.json"));
  EXPECT_TRUE(fs::exists(dir_ / "report.html"));
  for (const char* pass : {"full", "dark", "ambient"})
    for (const char* kind : {"reference", "submission", "difference", "tolerance"})
      EXPECT_TRUE(fs::exists(dir_ / "sphere-warm" / (std::string(pass) + "_" + kind + ".png")))
          << pass << kind;
  EXPECT_FALSE(fs::exists(dir_ / "sphere-warm" / "ambient_submission.exr"));  // only on request
}

TEST_F(CliTest, ExrKeepsTheFloatsOfRendersAndTolerances) {
  CommandResult r =
      run("check ambient " + sample("ambient", "reference") + " --out " + dir_.string() + " --exr");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "sphere-warm" / "ambient_submission.exr"));
  EXPECT_TRUE(fs::exists(dir_ / "sphere-warm" / "ambient_reference.exr"));
  EXPECT_TRUE(fs::exists(dir_ / "sphere-warm" / "ambient_tolerance.exr"));
  EXPECT_TRUE(fs::exists(dir_ / "sphere-warm" / "ambient_difference.png"));
}

TEST_F(CliTest, GraderProblemsExitTwo) {
  EXPECT_EQ(run("check no-such-task " + sample("phong", "reference")).exit_code, 2);
  EXPECT_EQ(run("check phong " + (dir_ / "missing").string()).exit_code, 2);
  EXPECT_EQ(run("check phong").exit_code, 2);
  EXPECT_EQ(run("check phong " + sample("phong", "reference") + " --backend vulkan").exit_code, 2);
  EXPECT_EQ(run("frobnicate").exit_code, 2);
}

TEST_F(CliTest, BrokenTaskFileNamesFileAndLine) {
  fs::create_directories(dir_ / "broken");
  std::ofstream(dir_ / "broken" / "task.toml")
      << "name = \"broken\"\n[files]\nvertex = \"a.glsl\"\nfragment = 3\n";
  CommandResult r = run("check " + (dir_ / "broken").string() + " " + sample("phong", "reference"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("task.toml:4:"), std::string::npos) << r.output;
}

// A file that is not there is its own verdict (the student's side, exit 1), not a compile error.
TEST_F(CliTest, AMissingShaderFileIsItsOwnVerdict) {
  fs::create_directories(dir_ / "student");
  std::ofstream(dir_ / "student" / "phong_vert.glsl") << "#version 330 core\nvoid main() {}\n";
  const fs::path json = dir_ / "report.json";
  CommandResult r = run("check phong " + (dir_ / "student").string() + " --json " + json.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json report = read_json(json);
  EXPECT_EQ(report["verdict"], "missing_file");
  EXPECT_NE(report["diagnostics"][0]["message"].get<std::string>().find("missing"), std::string::npos);
}

}  // namespace

namespace {

// Hostile inputs found by probing, as a person meets them at the command line: each gets a
// clear answer, never a crash, a hang or a misleading message.
TEST_F(CliTest, ALineDirectiveWithAMissingSemicolonIsACompileErrorOnTheFilesOwnLine) {
  fs::copy(sample("phong", "reference"), dir_ / "s");
  std::string text = read_file(dir_ / "s" / "phong_frag.glsl");
  text.insert(text.find('\n') + 1, "#line 2147483640\n");
  const auto at = text.find("vec3 n = normalize(vNormal);");
  ASSERT_NE(at, std::string::npos);
  text.erase(text.find(';', at), 1);
  std::ofstream(dir_ / "s" / "phong_frag.glsl", std::ios::trunc) << text;
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  for (const char* limits : {"", " --timeout 0 --memory-mb 0"}) {
    SCOPED_TRACE(limits);
    CommandResult r = run("check phong " + (dir_ / "s").string() + " --json -" + limits);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    const nlohmann::json report = nlohmann::json::parse(r.output);
    EXPECT_EQ(report["verdict"], "compile_error");
    ASSERT_FALSE(report["diagnostics"].empty());
    for (const auto& d : report["diagnostics"]) {
      EXPECT_GE(d["line"].get<int>(), 0);
      EXPECT_LE(d["line"].get<int>(), lines) << d.dump();
    }
  }
}

TEST_F(CliTest, ATaskFileThatIsAPipeIsRefusedAtOnce) {
  const fs::path fifo = dir_ / "task.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // `timeout` guards the test, not the grader: a grader that waits on the pipe fails here.
  CommandResult r = run("check " + fifo.string() + " " + sample("phong", "reference"), "timeout 20");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("named pipe"), std::string::npos) << r.output;
  CommandResult folder = run("check " + dir_.string() + " " + sample("phong", "reference"), "timeout 20");
  EXPECT_EQ(folder.exit_code, 2) << folder.output;
  EXPECT_NE(folder.output.find("named pipe"), std::string::npos) << folder.output;
}

TEST_F(CliTest, AMemoryLimitTooSmallForTheDriverSaysSoWithTheOptionToChange) {
  CommandResult r = run("check phong " + sample("phong", "reference") + " --memory-mb 200");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("raise --memory-mb"), std::string::npos) << r.output;
  CommandResult big = run("check phong " + sample("phong", "reference") + " --resolution 2048");
  EXPECT_EQ(big.exit_code, 2) << big.output;
  EXPECT_NE(big.output.find("px is the most that fits"), std::string::npos) << big.output;
}

// A scene whose object the camera never sees cannot tell right from wrong: the task is refused
// at that scene, naming it, before any submission is judged.
TEST_F(CliTest, ASceneThatDrawsNothingIsRefusedAtItsLine) {
  std::string text = read_file(fs::path(GRADER_SOURCE_DIR) / "tests/data/tasks/phong-mini/task.toml");
  const std::string folder = "folder = \"../../../../reference/phong\"";
  ASSERT_NE(text.find(folder), std::string::npos);
  text.replace(text.find(folder), folder.size(),
               "folder = \"" + std::string(GRADER_SOURCE_DIR) + "/reference/phong\"");
  const std::string model = "model = { rotate = [20.0, 35.0, 0.0] }";
  ASSERT_NE(text.find(model), std::string::npos);
  text.replace(text.find(model), model.size(),
               "model = { rotate = [20.0, 35.0, 0.0], translate = [500.0, 0.0, 0.0] }");
  std::ofstream(dir_ / "task.toml") << text;
  CommandResult r =
      run("check " + (dir_ / "task.toml").string() + " " + sample("phong", "reference") + " --no-cache");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const int scene_line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + text.find("[[scenes]]"), '\n'));
  EXPECT_NE(r.output.find("task.toml:" + std::to_string(scene_line) + ":"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("draws nothing of scene 'sphere'"), std::string::npos) << r.output;
}

TEST_F(CliTest, AnEndlessLoopTimesOutWithAReport) {
  const fs::path json = dir_ / "report.json";
  CommandResult r = run("check phong " + std::string(GRADER_SOURCE_DIR) +
                        "/tests/data/hostile/endless-loop --timeout 2 --json " + json.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const nlohmann::json report = read_json(json);
  EXPECT_EQ(report["verdict"], "timeout");
  EXPECT_EQ(report["findings"][0]["code"], "submission.timeout");
  EXPECT_EQ(report["terms"]["diffuse"]["status"], "untested");
}

}  // namespace

namespace {

TEST_F(CliTest, VerifyPassesForEveryShippedTaskAndWritesJUnit) {
  const fs::path junit = dir_ / "verify.xml";
  CommandResult r =
      run("verify --samples " + std::string(GRADER_SOURCE_DIR) + "/submissions --junit " + junit.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(" passed, 0 failed"), std::string::npos) << r.output;
  const std::string xml = read_file(junit);
  EXPECT_NE(xml.find("<testsuite name=\"phong\""), std::string::npos);
  EXPECT_EQ(xml.find("<failure"), std::string::npos) << xml;
  const std::string xmllint = "xmllint --noout --schema " + std::string(GRADER_SOURCE_DIR) +
                              "/tests/data/junit/junit-jenkins.xsd " + junit.string();
  EXPECT_EQ(std::system(xmllint.c_str()), 0) << xml;
}

TEST_F(CliTest, VerifyFailsWhenASampleIsMislabelled) {
  const fs::path samples = dir_ / "samples";
  fs::create_directories(samples / "phong");
  fs::copy(sample("phong", "mistake-specular-not-gated"), samples / "phong" / "labelled-wrong");
  std::ofstream(samples / "phong" / "labelled-wrong" / "expect.toml") << "verdict = \"pass\"\nwrong = []\n";
  CommandResult r = run("verify phong --samples " + samples.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("BAD"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("expected pass"), std::string::npos) << r.output;
}

}  // namespace

namespace {

// softpipe is a second rasterizer with different arithmetic: every sample, every library
// mistake and the CPU oracle must come out as on llvmpipe, whose verdicts the labels are.
// Softpipe, Mesa's second rasterizer, with arithmetic of its own, on every shipped task's hard
// cases (verify --scenes, one test per task so that ctest spreads them): every correct
// formulation among the samples passes; every library mistake that shows there is blamed on its
// own terms only; the CPU oracle agrees. (The same verify
// over every scene, on llvmpipe, is VerifyPassesForEveryShippedTaskAndWritesJUnit.)
struct HardCases {
  const char* task;
  const char* scenes;  // scenes and scene/light setups; empty: every scene (the task is small)
};

void PrintTo(const HardCases& cases, std::ostream* os) { *os << cases.task; }

class SoftpipeTest : public ::testing::TestWithParam<HardCases> {};

// From verify's output: each sample's and library mistake's row, name -> "verdict [wrong terms]".
std::map<std::string, std::string> verdict_rows(const std::string& output) {
  static const std::set<std::string> verdicts = {
      "pass", "fail", "compile_error", "link_error", "interface_error", "timeout", "crash"};
  std::map<std::string, std::string> rows;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string mark, name, verdict, wrong;
    if (!(words >> mark >> name >> verdict >> wrong) || !verdicts.contains(verdict)) continue;
    rows[name] = verdict + " " + wrong;
  }
  return rows;
}

TEST_P(SoftpipeTest, GivesTheSameVerdictsOnTheHardCases) {
  const HardCases& cases = GetParam();
  // The correct formulations among the samples; the mistakes are the library's (softpipe is slow).
  const grader::support::ScopedTestFolder samples_folder;
  const fs::path& samples = samples_folder.path();
  fs::create_directories(samples / cases.task);
  for (const auto& entry :
       fs::directory_iterator(std::string(GRADER_SOURCE_DIR) + "/submissions/" + cases.task))
    if (read_file(entry.path() / "expect.toml").find("verdict = \"pass\"") != std::string::npos)
      fs::copy(entry.path(), samples / cases.task / entry.path().filename(), fs::copy_options::recursive);
  std::string arguments = std::string("verify ") + cases.task + " --samples " + samples.string();
  if (*cases.scenes) arguments += std::string(" --scenes ") + cases.scenes;
  CommandResult r = run(arguments, "GALLIUM_DRIVER=softpipe");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(" passed, 0 failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("reference against the CPU oracle"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("correct-"), std::string::npos) << r.output;  // the formulations were graded
  // The same verdicts as llvmpipe on the same scenes, row by row: every correct formulation and
  // every library mistake, the wrong terms included (a mistake that passes on these scenes
  // passes on both rasterizers).
  CommandResult llvmpipe = run(arguments);
  EXPECT_EQ(llvmpipe.exit_code, 0) << llvmpipe.output;
  const std::map<std::string, std::string> soft = verdict_rows(r.output),
                                           llvm = verdict_rows(llvmpipe.output);
  EXPECT_GT(soft.size(), 5u) << r.output;
  EXPECT_EQ(soft, llvm) << "softpipe:\n" << r.output << "\nllvmpipe:\n" << llvmpipe.output;
}

INSTANTIATE_TEST_SUITE_P(
    EveryTask, SoftpipeTest,
    ::testing::Values(
        HardCases{"headlight", ""}, HardCases{"ambient", ""},
        HardCases{"diffuse", "sphere/behind,grazing-plane,tiny-far,huge-mirrored"},
        HardCases{"phong",
                  "sphere/behind,sharp-highlight,grazing-plane,tiny-far,huge-mirrored,degenerate-mesh"},
        HardCases{"point",
                  "sphere/behind,plane/on-surface,plane/just-above,hard-plane,tiny-far,huge-mirrored"},
        HardCases{"spot", "sphere/key,sphere/behind,hard-plane,tiny-far,huge-mirrored"},
        HardCases{"blinn", "sphere/behind,hard-plane,tiny-far,huge-mirrored"},
        HardCases{"emission", "sphere/behind,hard-plane,tiny-far,huge-mirrored"},
        HardCases{"gouraud", "coarse-sphere/behind,hard-plane,tiny-far,huge-mirrored"},
        HardCases{"flat", "coarse-sphere/behind,hard-plane,tiny-far,huge-mirrored"}),
    [](const ::testing::TestParamInfo<HardCases>& param_info) { return std::string(param_info.param.task); });

TEST_F(CliTest, SoftpipeIsASecondRasterizer) {
  // The tests above are worth something only if GALLIUM_DRIVER really switches the renderer.
  const fs::path json = dir_ / "report.json";
  CommandResult r = run("check ambient " + sample("ambient", "reference") + " --json " + json.string(),
                        "GALLIUM_DRIVER=softpipe");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read_json(json)["renderer"].get<std::string>().find("softpipe"), std::string::npos);
}

TEST_F(CliTest, VerifyOfSomeScenesOnlyAcceptsAMistakeTheyDoNotShow) {
  // The ungated highlight shows only with the light from behind: on sphere/key alone it passes,
  // and that is no failure of a scoped verify; an unknown scene is the caller's error (exit 2).
  CommandResult r = run("verify phong --samples " + dir_.string() + " --scenes sphere/key");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::size_t line = r.output.find("specular.not_gated");
  ASSERT_NE(line, std::string::npos) << r.output;
  EXPECT_NE(r.output.substr(line, r.output.find('\n', line) - line).find("pass"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("tiny-far"), std::string::npos) << r.output;  // only the scene asked for
  EXPECT_EQ(run("verify phong --samples " + dir_.string() + " --scenes no-such-scene").exit_code, 2);
}

}  // namespace

namespace {

TEST_F(CliTest, WatchGradesAgainWhenAShaderIsSaved) {
  const fs::path student = dir_ / "student", log = dir_ / "watch.log";
  fs::copy(sample("phong", "reference"), student);
  const pid_t child = fork();
  if (child == 0) {
    FILE* out = std::freopen(log.c_str(), "w", stdout);
    (void)out;
    execl(GRADER_BINARY, GRADER_BINARY, "check", "phong", student.c_str(), "--watch",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  auto count = [&](const std::string& what) {
    const std::string text = read_file(log);
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  for (int i = 0; i < 200 && count("watching") < 1; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(count("phong: pass"), 1u);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  fs::copy_file(sample("phong", "mistake-diffuse-not-clamped") + "/phong_frag.glsl",
                student / "phong_frag.glsl", fs::copy_options::overwrite_existing);
  for (int i = 0; i < 200 && count("watching") < 2; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(count("phong: fail"), 1u);
  EXPECT_EQ(count("diffuse.not_clamped"), 1u);
  kill(child, SIGINT);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace

namespace {

// Runs `grader ARGUMENTS` with standard output and standard error apart.
struct Streams {
  int exit_code = -1;
  std::string out, err;
};
Streams run_apart(const std::string& arguments, const fs::path& dir) {
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string command =
      std::string(GRADER_BINARY) + " " + arguments + " > " + out.string() + " 2> " + err.string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out),
          read_file(err)};
}

TEST_F(CliTest, VersionComesFromTheProject) {
  const CommandResult r = run("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("grader ", 0), 0u) << r.output;
  EXPECT_NE(r.output.find('.'), std::string::npos) << r.output;
}

TEST_F(CliTest, AnUnknownCommandIsNamedWithTheClosestOne) {
  CommandResult r = run("chek phong " + sample("phong", "reference"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown command 'chek'; did you mean 'check'?"), std::string::npos) << r.output;
  r = run("frobnicate");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown command 'frobnicate' (grader --help lists the commands)"),
            std::string::npos)
      << r.output;
}

TEST_F(CliTest, ColourFollowsTheColorOptionAndNoColor) {
  const std::string check = "check phong " + sample("phong", "mistake-diffuse-not-clamped");
  EXPECT_NE(run("--color=always " + check).output.find("\033["), std::string::npos);
  EXPECT_NE(run(check + " --color always").output.find("\033["), std::string::npos);
  EXPECT_EQ(run("--color=never " + check).output.find("\033["), std::string::npos);
  EXPECT_EQ(run(check, "NO_COLOR=1").output.find("\033["), std::string::npos);
  EXPECT_EQ(run("--color=sometimes " + check).exit_code, 2);
}

// "-" is standard output for every output-file option; what is for people goes to standard
// error meanwhile, so that the output stays whole.
TEST_F(CliTest, DashIsStandardOutputForEveryOutputFile) {
  Streams s = run_apart("check phong " + sample("phong", "reference") + " --gradescope -", dir_);
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["score"], 10.0) << s.out;
  EXPECT_FALSE(fs::exists("-"));
  s = run_apart("verify phong --scenes sphere --junit -", dir_);
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(s.out.rfind("<?xml", 0), 0u) << s.out;
  EXPECT_NE(s.err.find(" passed, 0 failed"), std::string::npos) << s.err;
}

// A tasks/ folder in the current directory adds its tasks; it hides none of the shipped ones.
TEST_F(CliTest, ATasksFolderHereHidesNoShippedTask) {
  fs::create_directories(dir_ / "tasks");
  fs::copy(std::string(GRADER_SOURCE_DIR) + "/tests/data/course-colour", dir_ / "tasks" / "course-colour",
           fs::copy_options::recursive);
  const fs::path before = fs::current_path();
  fs::current_path(dir_);
  const std::vector<std::string> tasks = grader::list_tasks();
  fs::current_path(before);
  EXPECT_NE(std::find(tasks.begin(), tasks.end(), "course-colour"), tasks.end());
  EXPECT_NE(std::find(tasks.begin(), tasks.end(), "phong"), tasks.end());
}

// A submission uploaded as a folder inside the folder is graded; its errors name the path.
TEST_F(CliTest, AShaderInAFolderBelowIsGradedAndNamedByItsPath) {
  fs::create_directories(dir_ / "upload" / "hw3");
  for (const char* file : {"phong_vert.glsl", "phong_frag.glsl"})
    fs::copy(sample("phong", "compile-error-typo") + "/" + file, dir_ / "upload" / "hw3" / file);
  const CommandResult r = run("check phong " + (dir_ / "upload").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find((dir_ / "upload").string() + "/hw3/phong_vert.glsl:19:"), std::string::npos)
      << r.output;
}

// A student whose files are in a folder below is graded once: the next run keeps the report.
TEST_F(CliTest, AStudentWithFilesInAFolderBelowIsNotGradedTwice) {
  fs::create_directories(dir_ / "class" / "alice" / "hw3");
  for (const char* file : {"phong_vert.glsl", "phong_frag.glsl"})
    fs::copy(sample("phong", "reference") + "/" + file, dir_ / "class" / "alice" / "hw3" / file);
  fs::create_directories(dir_ / "class" / "bob");  // nothing in it
  const std::string grade = "grade phong " + (dir_ / "class").string() + " --out " + (dir_ / "out").string() +
                            " --workers 1 --no-html";
  CommandResult r = run(grade);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(dir_ / "out" / "alice" / "report.json")["verdict"], "pass");
  r = run(grade);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resuming: 2 of 2 already graded"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("graded again"), std::string::npos) << r.output;
}

}  // namespace

namespace {

// For disputes: every report names the task by a digest of its files, the same for the same
// task whatever report it is (JSON, Gradescope, PrairieLearn, HTML), another once a file of the
// task changes.
TEST_F(CliTest, EveryReportCarriesTheTasksDigest) {
  const std::string folder = sample("phong", "mistake-diffuse-not-clamped");
  const fs::path out = dir_ / "out";
  const auto r = run("check phong " + folder + " --json " + (dir_ / "r.json").string() + " --gradescope " +
                     (dir_ / "gs.json").string() + " --prairielearn " + (dir_ / "pl.json").string() +
                     " --out " + out.string() + " --quiet");
  ASSERT_EQ(r.exit_code, 1) << r.output;
  const std::string digest = read_json(dir_ / "r.json")["task_digest"];
  EXPECT_EQ(digest.size(), 32u) << digest;
  EXPECT_EQ(read_json(dir_ / "gs.json")["extra_data"]["task_digest"], digest);
  EXPECT_EQ(read_json(dir_ / "pl.json")["task_digest"], digest);
  EXPECT_NE(read_file(out / "report.html").find(digest.substr(0, 16)), std::string::npos);
  // The same task in another folder is the same task; one changed word makes another.
  const fs::path copy = dir_ / "tasks" / "phong";
  fs::create_directories(copy.parent_path());
  fs::copy(std::string(GRADER_SOURCE_DIR) + "/tasks/phong", copy, fs::copy_options::recursive);
  fs::copy(std::string(GRADER_SOURCE_DIR) + "/tasks/meshes", copy.parent_path() / "meshes",
           fs::copy_options::recursive);
  std::string toml = read_file(copy / "task.toml");
  const std::string folder_line = "folder = \"../../reference/phong\"";
  toml.replace(toml.find(folder_line), folder_line.size(),
               "folder = \"" + std::string(GRADER_SOURCE_DIR) + "/reference/phong\"");
  std::ofstream(copy / "task.toml", std::ios::trunc) << toml;
  run("check " + copy.string() + " " + folder + " --json " + (dir_ / "copy.json").string() + " --quiet");
  const std::string copied = read_json(dir_ / "copy.json")["task_digest"];
  EXPECT_NE(copied, digest);  // its task.toml names the reference by another path
  std::ofstream(copy / "task.toml", std::ios::app) << "\n# a comment\n";
  run("check " + copy.string() + " " + folder + " --json " + (dir_ / "changed.json").string() + " --quiet");
  EXPECT_NE(read_json(dir_ / "changed.json")["task_digest"], copied);
}

// A scene with its own resolution (tiny-far in phong: 64 px) is drawn, judged and reported at
// it; --resolution scales it with the task's.
TEST_F(CliTest, AScenesOwnResolutionIsWhatItIsDrawnAndReportedAt) {
  const std::string folder = sample("phong", "mistake-diffuse-not-clamped");
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run("check phong " + folder + " --json " + (dir_ / "r.json").string() + " --out " + out.string() +
                " --quiet")
                .exit_code,
            1);
  const nlohmann::json report = read_json(dir_ / "r.json");
  EXPECT_EQ(report["resolution"], 128);
  EXPECT_EQ(report["scenes"]["sphere/key"]["resolution"], 128);
  EXPECT_EQ(report["scenes"]["tiny-far/key"]["resolution"], 64);
  EXPECT_EQ(report["scenes"]["tiny-far/key"]["wrong"], nlohmann::json::array({"diffuse"}));
  const std::string html = read_file(out / "report.html");
  EXPECT_NE(html.find("at 128 x 128 pixels (some scenes at 64 x 64)"), std::string::npos);
  ASSERT_EQ(
      run("check phong " + folder + " --resolution 96 --json " + (dir_ / "r96.json").string() + " --quiet")
          .exit_code,
      1);
  const nlohmann::json scaled = read_json(dir_ / "r96.json");
  EXPECT_EQ(scaled["resolution"], 96);
  EXPECT_EQ(scaled["scenes"]["sphere/key"]["resolution"], 96);
  EXPECT_EQ(scaled["scenes"]["tiny-far/key"]["resolution"], 48);
}

}  // namespace
