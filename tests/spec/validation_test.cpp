// Task specs that parse but cannot mean what their author wants: a misspelt uniform, no term
// that earns a point, a file the task names that is not there. Each is an error that names
// the task file's line, before any submission is graded against it.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/problem.h"
#include "spec/task.h"

namespace grader::spec {
namespace {

namespace fs = std::filesystem;

const std::string kMini = std::string(GRADER_SOURCE_DIR) + "/tests/data/tasks/phong-mini";
const std::string kReference = std::string(GRADER_SOURCE_DIR) + "/reference/phong";

std::string read(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// The line (1-based) of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const auto at = text.find(needle);
  return at == std::string::npos ? 0
                                 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
}

class SpecValidation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spec-validation-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    text_ = read(kMini + "/task.toml");
    replace(text_, "folder = \"../../../../reference/phong\"", "folder = \"" + kReference + "\"");
  }
  void TearDown() override { fs::remove_all(dir_); }
  Result<Task> load() {
    write(dir_ / "task.toml", text_);
    return load_task((dir_ / "task.toml").string());
  }
  fs::path dir_;
  std::string text_;
};

TEST_F(SpecValidation, TheMiniTaskLoads) {
  Result<Task> task = load();
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
}

TEST_F(SpecValidation, AMisspeltRequiredUniformIsNamedAtItsLine) {
  replace(text_, "[files]", "[interface]\nrequired_uniforms = [\"uKa\", \"uKdd\"]\n\n[files]");
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.line, line_of(text_, "required_uniforms"));
  EXPECT_NE(task.error().message.find("'uKdd' is not a uniform the grader sets"), std::string::npos)
      << task.error().message;
  EXPECT_NE(task.error().message.find("uKd,"), std::string::npos) << "it lists the uniforms it sets";
}

TEST_F(SpecValidation, EveryWeightZeroIsRefused) {
  for (const char* term : {"ambient", "diffuse", "specular"})
    replace(text_, "[terms." + std::string(term) + "]\nweight = ",
            "[terms." + std::string(term) + "]\nweight = 0 # was ");
  // "weight = 0 # was 2" keeps the line count; the old number is a comment now.
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_NE(task.error().message.find("every term has weight 0"), std::string::npos) << task.error().message;
  EXPECT_GT(task.error().where.line, 0);
}

TEST_F(SpecValidation, AReferenceWithoutTheNamedShaderIsNamedAtTheFolderLine) {
  const fs::path half = dir_ / "half-reference";
  fs::create_directories(half);
  fs::copy_file(kReference + "/phong_vert.glsl", half / "phong_vert.glsl");
  replace(text_, "folder = \"" + kReference + "\"", "folder = \"" + half.string() + "\"");
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.file, (dir_ / "task.toml").string());
  EXPECT_EQ(task.error().where.line, line_of(text_, "folder = "));
  EXPECT_NE(task.error().message.find("has no phong_frag.glsl"), std::string::npos) << task.error().message;
}

TEST_F(SpecValidation, AMissingMeshFileIsNamedAtItsScene) {
  text_ +=
      "\n[[scenes]]\nname = \"bunny\"\nmesh = { shape = \"obj\", file = \"meshes/bunny.obj\" }\n"
      "lights = [\"key\"]\n";
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.line, line_of(text_, "meshes/bunny.obj"));
  EXPECT_NE(task.error().message.find("bunny.obj' of scene 'bunny' does not exist"), std::string::npos)
      << task.error().message;
}

TEST_F(SpecValidation, AMistakeWithoutBothShadersIsRefused) {
  const fs::path mistake = dir_ / "mistakes" / "half";
  write(mistake / "mistake.toml",
        "code = \"diffuse.half\"\nterms = [\"diffuse\"]\nmessage = \"m\"\nhint = \"h\"\n");
  fs::copy_file(kReference + "/phong_vert.glsl", mistake / "phong_vert.glsl");
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.file, (mistake / "mistake.toml").string());
  EXPECT_NE(task.error().message.find("has no phong_frag.glsl"), std::string::npos) << task.error().message;
}

}  // namespace
}  // namespace grader::spec
