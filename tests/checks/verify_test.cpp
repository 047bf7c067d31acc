// `verify` as CI for a task: mutation testing through the mistake library, the scene table,
// and the CPU oracle that proves the reference means what the contract says.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "checks/samples.h"
#include "checks/verify.h"
#include "grader/grader.h"
#include "session/session.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

const std::string kMini = std::string(GRADER_SOURCE_DIR) + "/tests/data/tasks/phong-mini";

// The mini task's text with its reference folder replaced by `folder` (the copy lives elsewhere).
std::string mini_task_text(const std::string& folder) {
  std::string text = read_file(kMini + "/task.toml");
  const std::string from = "folder = \"../../../../reference/phong\"";
  text.replace(text.find(from), from.size(), "folder = \"" + folder + "\"");
  return text;
}

const std::string kReferenceFolder = std::string(GRADER_SOURCE_DIR) + "/reference/phong";

TEST(Verify, EveryLibraryMistakeIsDetectedAndNamed) {
  auto task = load_task(kMini);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_EQ(task->mistakes.size(), 3u);
  auto verified = verify_task(*task, {}, CheckOptions{}, {});
  ASSERT_TRUE(verified.has_value()) << verified.error().message;
  EXPECT_TRUE(verified->ok());
  ASSERT_EQ(verified->mistakes.size(), 3u);
  for (const MistakeRow& row : verified->mistakes) {
    SCOPED_TRACE(row.mistake.code);
    EXPECT_TRUE(row.detected);
    EXPECT_TRUE(row.named);
    EXPECT_FALSE(row.detected_by.empty());
  }
  // The diagnosis in figures: the three mistakes fail and each is named as itself; the
  // reference passes and is not counted.
  EXPECT_EQ(verified->diagnosis.failing, 3u);
  EXPECT_EQ(verified->diagnosis.named, 3u);
  EXPECT_EQ(verified->diagnosis.names, 3u);
  EXPECT_EQ(verified->diagnosis.right, 3u);
  EXPECT_EQ(verified->diagnosis.unlabelled, 0u);
  // The ungated highlight shows only with the light from behind.
  const auto gated = std::find_if(verified->mistakes.begin(), verified->mistakes.end(),
                                  [](const MistakeRow& r) { return r.mistake.code == "specular.not_gated"; });
  ASSERT_NE(gated, verified->mistakes.end());
  EXPECT_EQ(gated->detected_by, (std::vector<spec::SetupName>{{"sphere", "back"}}));
  // The wrong reflection shows only with the light in front, so each setup is needed.
  const auto reflect =
      std::find_if(verified->mistakes.begin(), verified->mistakes.end(),
                   [](const MistakeRow& r) { return r.mistake.code == "specular.reflect_sign"; });
  ASSERT_NE(reflect, verified->mistakes.end());
  EXPECT_EQ(reflect->detected_by, (std::vector<spec::SetupName>{{"sphere", "key"}}));
  EXPECT_TRUE(verified->redundant.empty());
}

TEST(Verify, RedundancyIsJudgedPerSceneOverAllItsLights) {
  auto task = load_task(kMini);
  ASSERT_TRUE(task.has_value());
  // The mini task's one scene is needed: only it detects anything.
  auto alone = verify_task(*task, {}, CheckOptions{}, {});
  ASSERT_TRUE(alone.has_value());
  EXPECT_TRUE(alone->redundant.empty());
  // Its twin detects the same mistakes, so each of the two could go alone, but not both.
  spec::Scene twin = task->scenes.front();
  twin.name = "twin";
  task->scenes.push_back(twin);
  auto verified = verify_task(*task, {}, CheckOptions{}, {});
  ASSERT_TRUE(verified.has_value());
  EXPECT_EQ(verified->redundant, (std::vector<std::string>{"sphere", "twin"}));
  EXPECT_EQ(verified->droppable_together, std::vector<std::string>{"sphere"});
  // A setup that adds nothing inside a needed scene does not make the scene redundant.
  std::erase_if(task->mistakes, [](const spec::Mistake& m) { return m.code == "specular.reflect_sign"; });
  task->scenes.pop_back();
  auto fewer = verify_task(*task, {}, CheckOptions{}, {});
  ASSERT_TRUE(fewer.has_value());
  EXPECT_TRUE(fewer->redundant.empty());
}

TEST(Verify, TheOracleAgreesWithTheReference) {
  auto task = load_task(kMini);
  ASSERT_TRUE(task.has_value());
  auto verified = verify_task(*task, {}, CheckOptions{}, {});
  ASSERT_TRUE(verified.has_value());
  ASSERT_EQ(verified->oracle.size(), 2u * 5u);  // two setups x (full, dark, three terms)
  for (const OracleRow& row : verified->oracle) {
    SCOPED_TRACE(spec::setup_label(row.setup) + " " + row.pass);
    EXPECT_TRUE(row.ok);
    EXPECT_EQ(row.non_finite, 0u);
  }
}

class BrokenReference : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    fs::create_directories(dir_ / "reference");
    std::ofstream(dir_ / "task.toml") << mini_task_text("reference");
    // A "reference" that does not clamp n.l: a task built on it cannot tell that mistake.
    for (const char* file : {"phong_vert.glsl", "phong_frag.glsl"})
      fs::copy_file(kMini + "/mistakes/diffuse-not-clamped/" + file, dir_ / "reference" / file);
  }
};

TEST_F(BrokenReference, TheOracleCatchesAReferenceThatMeansSomethingElse) {
  auto task = load_task(dir_.string());
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  auto verified = verify_task(*task, {}, CheckOptions{}, {});
  ASSERT_TRUE(verified.has_value());
  EXPECT_FALSE(verified->ok());
  const auto bad = std::count_if(verified->oracle.begin(), verified->oracle.end(),
                                 [](const OracleRow& r) { return !r.ok; });
  EXPECT_GT(bad, 0);
  for (const OracleRow& row : verified->oracle) {
    if (row.pass == "diffuse") {
      EXPECT_FALSE(row.ok) << spec::setup_label(row.setup);  // negative diffuse where it should be 0
    }
  }
}

TEST(Verify, AMalformedMistakeNamesItsFileAndLine) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir / "mistakes" / "typo");
  std::ofstream(dir / "task.toml") << mini_task_text(kReferenceFolder);
  std::ofstream(dir / "mistakes" / "typo" / "mistake.toml")
      << "code = \"diffuse.x\"\nterms = [\"difuse\"]\nmessage = \"m\"\nhint = \"h\"\n";
  auto task = load_task(dir.string());
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.file, (dir / "mistakes" / "typo" / "mistake.toml").string());
  EXPECT_EQ(task.error().where.line, 2);
  EXPECT_NE(task.error().message.find("difuse"), std::string::npos);
}

}  // namespace
}  // namespace grader::runner

namespace grader::runner {
namespace {

// A copy of the mini task whose only scene uses an OBJ mesh.
std::string obj_task(const fs::path& dir, const std::string& mesh_file) {
  fs::create_directories(dir);
  std::string text = mini_task_text(kReferenceFolder);
  const std::string mesh = "mesh = { shape = \"sphere\", slices = 32, stacks = 16 }";
  text.replace(text.find(mesh), mesh.size(), "mesh = { shape = \"obj\", file = \"" + mesh_file + "\" }");
  std::ofstream(dir / "task.toml") << text;
  return dir.string();
}

TEST(ObjScenes, AnObjMeshIsRenderedAndJudged) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  auto task =
      load_task(obj_task(dir, std::string(GRADER_SOURCE_DIR) + "/tests/data/meshes/cube_normals.obj"));
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  auto session = Session::open(*task, CheckOptions{});
  ASSERT_TRUE(session.has_value()) << session.error().message;
  const Report pass =
      (*session)->check({std::string(GRADER_SOURCE_DIR) + "/submissions/phong/correct-clamp", "", ""});
  EXPECT_EQ(pass.verdict, Verdict::pass);
  const Report fail = (*session)->check(
      {std::string(GRADER_SOURCE_DIR) + "/submissions/phong/mistake-ambient-uses-kd", "", ""});
  EXPECT_EQ(fail.verdict, Verdict::fail);
}

TEST(ObjScenes, AMalformedMeshIsTheTasksProblemWithFileAndLine) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir);
  std::ofstream(dir / "bad.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
  auto task = load_task(obj_task(dir, (dir / "bad.obj").string()));
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  auto session = Session::open(*task, CheckOptions{});
  ASSERT_FALSE(session.has_value());
  EXPECT_EQ(session.error().where.file, (dir / "bad.obj").string());
  EXPECT_EQ(session.error().where.line, 4);
  EXPECT_NE(format_problem(session.error()).find((dir / "bad.obj").string() + ":4"), std::string::npos)
      << format_problem(session.error());
}

// A sample's expect.toml is read into typed values: a verdict or a term that does not exist is
// its author's problem, at its line, not a label that can never match.
TEST(Samples, AnUnknownVerdictOrTermInExpectTomlNamesItsFileAndLine) {
  const grader::support::ScopedTestFolder root_folder;
  const fs::path& root = root_folder.path();
  const fs::path sample = root / "phong" / "typo";
  fs::create_directories(sample);
  std::ofstream(sample / "expect.toml") << "description = \"x\"\nverdict = \"fial\"\n";
  auto found = find_samples(root.string());
  ASSERT_FALSE(found.has_value());
  EXPECT_EQ(found.error().where.file, (sample / "expect.toml").string());
  EXPECT_EQ(found.error().where.line, 2);
  EXPECT_NE(found.error().message.find("'fial' is not a verdict (one of pass, fail, missing_file, compile_error"),
            std::string::npos)
      << found.error().message;
  std::ofstream(sample / "expect.toml") << "verdict = \"fail\"\nwrong = [\"diffuse\", \"difuse\"]\n";
  found = find_samples(root.string());
  ASSERT_FALSE(found.has_value());
  EXPECT_EQ(found.error().where.line, 2);
  EXPECT_NE(found.error().message.find("'difuse' is not a term"), std::string::npos) << found.error().message;
  std::ofstream(sample / "expect.toml") << "verdict = \"fail\"\nwrong = [\"diffuse\"]\n";
  found = find_samples(root.string());
  ASSERT_TRUE(found.has_value()) << format_problem(found.error());
  ASSERT_EQ(found->size(), 1u);
  EXPECT_EQ(found->front().verdict, Verdict::fail);
  EXPECT_EQ(found->front().wrong, std::set<spec::Term>{spec::Term::diffuse});
}

}  // namespace
}  // namespace grader::runner
