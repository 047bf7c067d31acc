// Task specs that parse but cannot mean what their author wants: a misspelt uniform, no term
// that earns a point, a file the task names that is not there. Each is an error that names
// the task file's line, before any submission is graded against it.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "grader/problem.h"
#include "spec/task.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader::spec {
namespace {

namespace fs = std::filesystem;

const std::string kMini = std::string(GRADER_SOURCE_DIR) + "/tests/data/tasks/phong-mini";
const std::string kReference = std::string(GRADER_SOURCE_DIR) + "/reference/phong";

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

class SpecValidation : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    text_ = read_file(kMini + "/task.toml");
    replace(text_, "folder = \"../../../../reference/phong\"", "folder = \"" + kReference + "\"");
  }
  Result<Task> load() {
    write(dir_ / "task.toml", text_);
    return load_task((dir_ / "task.toml").string());
  }
  std::string text_;
};

TEST_F(SpecValidation, TheMiniTaskLoads) {
  Result<Task> task = load();
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
}

TEST_F(SpecValidation, AMisspeltRequiredUniformIsNamedAtItsLine) {
  replace(text_, "required_uniforms = [\"uProjectionMatrix\"",
          "required_uniforms = [\"uKdd\", \"uProjectionMatrix\"");
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.line, line_of(text_, "required_uniforms"));
  EXPECT_NE(task.error().message.find("'uKdd' is not declared in [interface.uniforms]"), std::string::npos)
      << task.error().message;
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

// A reference folder or file that is something else is called what it is, not "missing".
TEST_F(SpecValidation, AReferenceThatIsAFileOrAPipeIsCalledWhatItIs) {
  const fs::path not_folder = dir_ / "reference-file";
  write(not_folder, "x");
  std::string text = text_;
  replace(text, "folder = \"" + kReference + "\"", "folder = \"" + not_folder.string() + "\"");
  write(dir_ / "task.toml", text);
  Result<Task> file = load_task((dir_ / "task.toml").string());
  ASSERT_FALSE(file.has_value());
  EXPECT_NE(file.error().message.find("is a file, not a folder"), std::string::npos) << file.error().message;
  const fs::path pipe_folder = dir_ / "reference-pipe";
  ASSERT_EQ(::mkfifo(pipe_folder.c_str(), 0600), 0);
  text = text_;
  replace(text, "folder = \"" + kReference + "\"", "folder = \"" + pipe_folder.string() + "\"");
  write(dir_ / "task.toml", text);
  Result<Task> pipe = load_task((dir_ / "task.toml").string());
  ASSERT_FALSE(pipe.has_value());
  EXPECT_NE(pipe.error().message.find("is a named pipe (FIFO), not a folder"), std::string::npos)
      << pipe.error().message;
  // A reference file that is a link to a device.
  const fs::path odd = dir_ / "odd-reference";
  fs::create_directories(odd);
  fs::copy_file(kReference + "/phong_vert.glsl", odd / "phong_vert.glsl");
  fs::create_symlink("/dev/zero", odd / "phong_frag.glsl");
  text = text_;
  replace(text, "folder = \"" + kReference + "\"", "folder = \"" + odd.string() + "\"");
  write(dir_ / "task.toml", text);
  Result<Task> device = load_task((dir_ / "task.toml").string());
  ASSERT_FALSE(device.has_value());
  EXPECT_NE(device.error().message.find("phong_frag.glsl"), std::string::npos) << device.error().message;
  EXPECT_NE(device.error().message.find("is a character device (such as /dev/zero), not a file"), std::string::npos)
      << device.error().message;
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

// A mistake's [parameter]: numbers fitted over a range, or words with labels; each fault named at
// its line in mistake.toml.
TEST_F(SpecValidation, AMistakesParameterIsReadAndEachFaultNamedAtItsLine) {
  const fs::path mistake = dir_ / "mistakes" / "scaled";
  fs::create_directories(mistake);
  fs::copy_file(kReference + "/phong_vert.glsl", mistake / "phong_vert.glsl");
  fs::copy_file(kReference + "/phong_frag.glsl", mistake / "phong_frag.glsl");
  const std::string head = "code = \"diffuse.scaled\"\nterms = [\"diffuse\"]\nmessage = \"m {value}\"\nhint = \"h\"\n";
  write(mistake / "mistake.toml", head + "[parameter]\nname = \"SCALE\"\nvalues = [2, 0.5]\nrange = [0.25, 8.0]\n");
  Result<Task> numbers = load();
  ASSERT_TRUE(numbers.has_value()) << numbers.error().message;
  ASSERT_EQ(numbers->mistakes.size(), 1u);
  const auto& p = numbers->mistakes[0].parameter;
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->numeric);
  EXPECT_EQ(p->values, (std::vector<std::string>{"2.0", "0.5"}));
  EXPECT_DOUBLE_EQ(p->low, 0.25);
  EXPECT_DOUBLE_EQ(p->high, 8.0);
  EXPECT_EQ(spec::with_parameter_value("m {value}", numbers->mistakes[0], "2.0"), "m 2.0");

  write(mistake / "mistake.toml", head + "[parameter]\nname = \"LIGHT\"\nvalues = [\"uLightA\", \"uLightB\"]\n"
                                         "labels = [\"light A\", \"light B\"]\n");
  Result<Task> words = load();
  ASSERT_TRUE(words.has_value()) << words.error().message;
  EXPECT_FALSE(words->mistakes[0].parameter->numeric);
  EXPECT_EQ(spec::with_parameter_value("by {value}, {value}", words->mistakes[0], "uLightB"), "by light B, light B");

  for (const auto& [table, line, words_said] : {
           std::tuple{"name = \"scale\"\nvalues = [1]\n", "name = \"scale\"", "macro name"},
           std::tuple{"name = \"S\"\nvalues = [1, \"a\"]\n", "values = [1, \"a\"]", "all numbers or all strings"},
           std::tuple{"name = \"S\"\nvalues = [\"a; }\"]\n", "values = [\"a; }\"]", "GLSL name or short expression"},
           std::tuple{"name = \"S\"\nvalues = [2]\nrange = [3, 4]\n", "range = [3, 4]", "hold every one"},
           std::tuple{"name = \"S\"\nvalues = [\"a\"]\nlabels = [\"x\", \"y\"]\n", "labels = ", "one label for each"},
           std::tuple{"name = \"S\"\nvalues = [\"a\"]\nrange = [1, 2]\n", "range = [1, 2]", "range is for numbers"},
           std::tuple{"name = \"S\"\nvalues = [1]\nstep = 2\n", "step = 2", "unknown key 'step'"}}) {
    SCOPED_TRACE(table);
    const std::string text = head + "[parameter]\n" + table;
    write(mistake / "mistake.toml", text);
    Result<Task> bad = load();
    ASSERT_FALSE(bad.has_value());
    EXPECT_EQ(bad.error().where.file, (mistake / "mistake.toml").string());
    EXPECT_EQ(bad.error().where.line, line_of(text, line));
    EXPECT_NE(bad.error().message.find(words_said), std::string::npos) << bad.error().message;
  }
}

// A task path that is not a regular file is refused at once, saying what it is: a FIFO would
// block the reader for ever, a link to /dev/zero would read until memory runs out, a folder
// read as a file said "needs the key 'name'".
TEST_F(SpecValidation, ATaskFileThatIsNotARegularFileIsRefusedAtOnce) {
  const fs::path fifo = dir_ / "fifo.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Result<Task> from_fifo = load_task(fifo.string());
  ASSERT_FALSE(from_fifo.has_value());
  EXPECT_EQ(from_fifo.error().where.file, fifo.string());
  EXPECT_NE(from_fifo.error().message.find("named pipe"), std::string::npos) << from_fifo.error().message;

  const fs::path zero = dir_ / "zero.toml";
  fs::create_symlink("/dev/zero", zero);
  Result<Task> from_zero = load_task(zero.string());
  ASSERT_FALSE(from_zero.has_value());
  EXPECT_NE(from_zero.error().message.find("character device"), std::string::npos)
      << from_zero.error().message;

  fs::create_directories(dir_ / "folder.toml");
  Result<Task> from_folder = load_task((dir_ / "folder.toml").string());
  ASSERT_FALSE(from_folder.has_value());
  EXPECT_NE(from_folder.error().message.find("is a folder"), std::string::npos)
      << from_folder.error().message;

  write(dir_ / "huge.toml", std::string(2 << 20, '#'));
  Result<Task> from_huge = load_task((dir_ / "huge.toml").string());
  ASSERT_FALSE(from_huge.has_value());
  EXPECT_NE(from_huge.error().message.find("at most 1 MiB"), std::string::npos) << from_huge.error().message;
}

TEST_F(SpecValidation, AMeshThatIsNotARegularFileIsNamedForWhatItIs) {
  fs::create_symlink("/dev/zero", dir_ / "zero.obj");
  fs::create_directories(dir_ / "folder.obj");
  for (const auto& [file, words] :
       {std::pair{"zero.obj", "character device"}, std::pair{"folder.obj", "is a folder"}}) {
    SCOPED_TRACE(file);
    std::string text = text_ + "\n[[scenes]]\nname = \"odd\"\nmesh = { shape = \"obj\", file = \"" + file +
                       "\" }\nlights = [\"key\"]\n";
    write(dir_ / "task.toml", text);
    Result<Task> task = load_task((dir_ / "task.toml").string());
    ASSERT_FALSE(task.has_value());
    EXPECT_EQ(task.error().where.line, line_of(text, file));
    EXPECT_NE(task.error().message.find(words), std::string::npos) << task.error().message;
  }
}

// Numbers that are finite as doubles but not as the GPU's floats, or large enough that what is
// derived from them overflows, are refused at their line; so is a resolution the grader could
// not grade within its own memory limit.
TEST_F(SpecValidation, NumbersTheGraderCannotRenderAreRefusedAtTheirLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"ka = [0.3, 0.15, 0.1]", "ka = [1e39, 0.15, 0.1]"},
      {"kd = [0.2, 0.55, 0.8]", "kd = [2000.0, 0.55, 0.8]"},
      {"rotate = [20.0, 35.0, 0.0]", "rotate = [20.0, 35.0, 0.0], translate = [1e30, 0.0, 0.0]"},
      {"rotate = [20.0, 35.0, 0.0]", "rotate = [20.0, 35.0, 0.0], scale = [1e30, 1.0, 1.0]"},
      {"direction = [-1.0, -0.8, -1.0]", "direction = [-1e30, -0.8, -1.0]"},
      {"resolution = 64", "resolution = 2048"},
  };
  for (const auto& [from, to] : cases) {
    SCOPED_TRACE(to);
    std::string text = text_;
    replace(text, from, to);
    if (to.starts_with("resolution")) {  // the mini task has two setups: give it the 13 of phong
      for (int i = 0; i < 6; ++i)
        text += "\n[[scenes]]\nname = \"more" + std::to_string(i) +
                "\"\nmesh = { shape = \"sphere\", slices = 16, stacks = 8 }\nlights = [\"key\", \"back\"]\n";
    }
    write(dir_ / "task.toml", text);
    Result<Task> task = load_task((dir_ / "task.toml").string());
    ASSERT_FALSE(task.has_value());
    const std::string first_word = to.substr(0, to.find(' '));
    EXPECT_EQ(task.error().where.line, line_of(text, to)) << format_problem(task.error());
    EXPECT_FALSE(task.error().message.empty());
  }
}

// Scenes of their own size that do not fit are named at the largest one's line, with a size that
// fits (lowering the task's resolution would not shrink them: they keep their own).
TEST_F(SpecValidation, ScenesOfTheirOwnSizeThatDoNotFitAreNamedWithASizeThatFits) {
  std::string scenes = "\n[[scenes]]\nname = \"huge\"\nresolution = 2048\n"
                       "mesh = { shape = \"sphere\", slices = 16, stacks = 8 }\nlights = [\"key\", \"back\"]\n";
  for (int i = 0; i < 6; ++i)
    scenes += "\n[[scenes]]\nname = \"more" + std::to_string(i) +
              "\"\nresolution = 1024\nmesh = { shape = \"sphere\", slices = 16, stacks = 8 }\nlights = [\"key\"]\n";
  const std::string text = text_ + scenes;
  write(dir_ / "task.toml", text);
  Result<Task> task = load_task((dir_ / "task.toml").string());
  ASSERT_FALSE(task.has_value());
  const std::string why = format_problem(task.error());
  EXPECT_EQ(task.error().where.line, line_of(text, "name = \"huge\"") - 1) << why;  // its [[scenes]] line
  EXPECT_NE(why.find("scenes 'huge', 'more0'"), std::string::npos) << why;
  EXPECT_NE(why.find("drawn at their own resolution (up to 2048 px)"), std::string::npos) << why;
  const auto at = why.find("give each at most ");
  ASSERT_NE(at, std::string::npos) << why;
  // The advice works: every scene at that size loads.
  const std::string size = why.substr(at + 18, why.find(' ', at + 18) - at - 18);
  std::string fixed = text;
  for (const char* from : {"resolution = 2048", "resolution = 1024"})
    for (auto p = fixed.find(from); p != std::string::npos; p = fixed.find(from))
      fixed.replace(p, std::string(from).size(), "resolution = " + size);
  write(dir_ / "task.toml", fixed);
  Result<Task> again = load_task((dir_ / "task.toml").string());
  EXPECT_TRUE(again.has_value()) << (again ? "" : format_problem(again.error()));
}

// A dotted key of thousands of parts made the TOML reader recurse until the stack overflowed
// (found by probing): refused at its line, in the task file and in a mistake file alike.
TEST_F(SpecValidation, AKeyOfThousandsOfDottedPartsIsRefusedAtItsLine) {
  std::string key = "a";
  for (int i = 0; i < 35000; ++i) key += ".a";
  text_ += "\n[" + key + "]\n";
  Result<Task> task = load();
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error().where.line, line_of(text_, "[a.a.a"));
  EXPECT_NE(task.error().message.find("dotted parts"), std::string::npos) << task.error().message;
}

}  // namespace
}  // namespace grader::spec
