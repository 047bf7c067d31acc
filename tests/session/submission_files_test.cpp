// Tests for session/submission_files: every way a student's file can be unusable gets a
// diagnostic that says what is wrong, where, and what to do; nothing hangs, nothing outside the
// submission's folder is read.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "session/isolate.h"
#include "session/submission_files.h"
#include "support/temp_folder.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

class SubmissionFilesTest : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    folder_ = dir_ / "student";
    fs::create_directories(folder_);
  }
  void TearDown() override {
    std::error_code ec;
    for (const auto& entry : fs::recursive_directory_iterator(dir_, ec))
      fs::permissions(entry.path(), fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_);
  }
  void write(const std::string& name, const std::string& bytes) {
    std::ofstream(folder_ / name, std::ios::binary) << bytes;
  }
  std::expected<std::string, Diagnostic> read(const std::string& name = "phong_frag.glsl") {
    return read_shader_file((folder_ / name).string(), name, "fragment", folder_.string());
  }
  std::string problem(const std::string& name = "phong_frag.glsl") {
    auto text = read(name);
    EXPECT_FALSE(text.has_value()) << name;
    return text ? std::string() : text.error().message;
  }
  fs::path folder_;
};

constexpr const char* kShader = "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n";

TEST_F(SubmissionFilesTest, APlainShaderIsReadAsItIs) {
  write("phong_frag.glsl", kShader);
  auto text = read();
  ASSERT_TRUE(text.has_value()) << text.error().message;
  EXPECT_EQ(*text, kShader);
}

TEST_F(SubmissionFilesTest, AFifoNamedLikeTheShaderIsRefusedWithoutWaitingOnIt) {
  ASSERT_EQ(mkfifo((folder_ / "phong_frag.glsl").c_str(), 0644), 0);
  // Opening a FIFO blocks until someone writes to it: run the read where a hang is a timeout.
  const IsolationResult ended = run_isolated(
      [&] {
        auto text = read();
        return !text && text.error().message.find("not a regular file") != std::string::npos ? 0 : 1;
      },
      {10.0, 0});
  EXPECT_EQ(ended.ending, IsolationResult::Ending::exited) << ended.message;
  EXPECT_EQ(ended.exit_code, 0);
}

TEST_F(SubmissionFilesTest, AFolderNamedLikeTheShaderIsNotAFile) {
  fs::create_directories(folder_ / "phong_frag.glsl");
  EXPECT_NE(problem().find("is a folder"), std::string::npos);
}

// Root reads any file: the reads run in a child that gives up root first.
int as_nobody(const std::function<int()>& work) {
  const IsolationResult ended = run_isolated(
      [&] {
        if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) return 3;
        return work();
      },
      {10.0, 0});
  return ended.ending == IsolationResult::Ending::exited ? ended.exit_code : 4;
}

TEST_F(SubmissionFilesTest, AnUnreadableFileOrFolderSaysSoAndIsNotCalledMissing) {
  fs::permissions(dir_, fs::perms::all, fs::perm_options::add);
  fs::permissions(folder_, fs::perms::all, fs::perm_options::add);
  write("phong_frag.glsl", kShader);
  fs::permissions(folder_ / "phong_frag.glsl", fs::perms::none);
  auto says_cannot_read = [&] {
    auto text = read();
    if (text) return 1;
    const std::string& m = text.error().message;
    return m.find("cannot read phong_frag.glsl") != std::string::npos &&
                   m.find("missing") == std::string::npos
               ? 0
               : 2;
  };
  EXPECT_EQ(as_nobody(says_cannot_read), 0) << "an unreadable file";
  fs::permissions(folder_ / "phong_frag.glsl", fs::perms::owner_read | fs::perms::owner_write);
  fs::permissions(folder_, fs::perms::none);
  EXPECT_EQ(as_nobody(says_cannot_read), 0) << "an unreadable folder";
}

TEST_F(SubmissionFilesTest, Latin1TextNamesTheByteAndWhereItIs) {
  write("phong_frag.glsl", "#version 330 core\n// caf\xe9\nout vec4 c;\n");
  auto text = read();
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find("not UTF-8"), std::string::npos) << text.error().message;
  EXPECT_NE(text.error().message.find("0xE9"), std::string::npos) << text.error().message;
  EXPECT_EQ(text.error().where.line, 2);
  EXPECT_EQ(text.error().where.column, 7);
}

TEST_F(SubmissionFilesTest, ByteSequencesThatAreNotStrictUtf8AreRefused) {
  for (const std::string bad : {"\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "\xe2\x82"}) {
    write("phong_frag.glsl", "// " + bad + "\n" + kShader);
    EXPECT_NE(problem().find("not UTF-8"), std::string::npos);
  }
}

TEST_F(SubmissionFilesTest, AByteOrderMarkGetsItsOwnDiagnostic) {
  write("phong_frag.glsl", std::string("\xef\xbb\xbf") + kShader);
  auto text = read();
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find("byte-order mark"), std::string::npos) << text.error().message;
  EXPECT_NE(text.error().message.find("without BOM"), std::string::npos);
  EXPECT_EQ(text.error().where.line, 1);
  EXPECT_EQ(text.error().where.column, 1);
}

TEST_F(SubmissionFilesTest, NonAsciiCodeNamesTheCharacterLineAndColumnButCommentsMayHoldAnyText) {
  write("phong_frag.glsl",
        "#version 330 core\n// caf\xc3\xa9 \xe2\x80\x9c ok in a comment\n/* and \xc3\xa9 here */\nout vec4 "
        "c;\nvoid main() { c = vec4(0.5 + caf\xc3\xa9); }\n");
  auto text = read();
  ASSERT_FALSE(text.has_value());
  EXPECT_NE(text.error().message.find("the character '\xc3\xa9'"), std::string::npos) << text.error().message;
  EXPECT_EQ(text.error().where.line, 5);
  EXPECT_EQ(text.error().where.column, 33);  // in characters, as an editor counts
  write("phong_frag.glsl", "#version 330 core\nout vec4 c;\nvoid main() { c = vec4(\xe2\x80\x9d); }\n");
  EXPECT_NE(problem().find("'\xe2\x80\x9d'"), std::string::npos);
  write("phong_frag.glsl", std::string("// caf\xc3\xa9\n/* \xe2\x80\x9c */\n") + kShader);
  EXPECT_TRUE(read().has_value());
}

TEST_F(SubmissionFilesTest, AFileOverTheLimitIsGivenItsExactSize) {
  write("phong_frag.glsl", std::string(kMaxShaderBytes + 1, '/'));
  const std::string message = problem();
  EXPECT_NE(message.find("is 262,145 bytes"), std::string::npos) << message;
  EXPECT_NE(message.find("at most 262,144 bytes (256 KiB)"), std::string::npos) << message;
  write("phong_frag.glsl", "// " + std::string(kMaxShaderBytes - 4, 'x') + "\n");
  EXPECT_TRUE(read().has_value());
}

TEST_F(SubmissionFilesTest, LinksThatLoopOrLeadNowhereAreCalledWhatTheyAre) {
  fs::create_symlink("phong_frag.glsl", folder_ / "phong_frag.glsl");
  EXPECT_NE(problem().find("leads back to itself"), std::string::npos) << problem();
  fs::remove(folder_ / "phong_frag.glsl");
  fs::create_symlink("gone.glsl", folder_ / "phong_frag.glsl");
  EXPECT_NE(problem().find("a link to a file that does not exist"), std::string::npos) << problem();
  fs::remove(folder_ / "phong_frag.glsl");
  write("real.glsl", kShader);
  fs::create_symlink("real.glsl", folder_ / "phong_frag.glsl");  // inside the folder: fine
  EXPECT_TRUE(read().has_value());
}

TEST_F(SubmissionFilesTest, ALinkedFolderInsideTheSubmissionIsNeverFollowedOut) {
  fs::create_directories(dir_ / "elsewhere");
  std::ofstream(dir_ / "elsewhere" / "secret.glsl") << kShader;
  fs::create_directory_symlink(dir_ / "elsewhere", folder_ / "d");
  fs::create_symlink("d/secret.glsl", folder_ / "phong_frag.glsl");
  EXPECT_NE(problem().find("outside the submission folder"), std::string::npos) << problem();
  fs::create_directories(folder_ / "inner");
  std::ofstream(folder_ / "inner" / "frag.glsl") << kShader;
  fs::create_directory_symlink("inner", folder_ / "i");
  fs::create_symlink("i/frag.glsl", folder_ / "phong_vert.glsl");
  EXPECT_TRUE(read("phong_vert.glsl").has_value());
}

// Students upload folders: the task's file is found anywhere below the submission folder.
TEST_F(SubmissionFilesTest, AFileInAFolderBelowIsFoundByItsPath) {
  fs::create_directories(folder_ / "hw3" / "shaders");
  std::ofstream(folder_ / "hw3" / "shaders" / "phong_frag.glsl") << "#version 330 core\n";
  std::ofstream(folder_ / "hw3" / "notes.txt") << "x";
  auto found = find_shader_file(folder_.string(), "phong_frag.glsl", "fragment");
  ASSERT_TRUE(found.has_value()) << found.error().diagnostic.message;
  EXPECT_EQ(*found, "hw3/shaders/phong_frag.glsl");
  // The folder's own file comes first.
  write("phong_frag.glsl", "#version 330 core\n");
  EXPECT_EQ(find_shader_file(folder_.string(), "phong_frag.glsl", "fragment").value(), "phong_frag.glsl");
}

TEST_F(SubmissionFilesTest, TwoCandidatesOrNoneSayWhatWasFound) {
  fs::create_directories(folder_ / "old");
  fs::create_directories(folder_ / "new");
  std::ofstream(folder_ / "old" / "phong_frag.glsl") << "a";
  std::ofstream(folder_ / "new" / "phong_frag.glsl") << "b";
  auto two = find_shader_file(folder_.string(), "phong_frag.glsl", "fragment");
  ASSERT_FALSE(two.has_value());
  EXPECT_EQ(
      two.error().diagnostic.message,
      "the submission holds 2 files named phong_frag.glsl at the same depth (new/phong_frag.glsl, "
      "old/phong_frag.glsl); the grader cannot tell which to grade: keep one");
  auto none = find_shader_file(folder_.string(), "phong_vert.glsl", "vertex");
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().diagnostic.where.file, "phong_vert.glsl");
  EXPECT_NE(none.error().diagnostic.message.find("which holds new/phong_frag.glsl, old/phong_frag.glsl: rename yours to "
                                      "phong_vert.glsl"),
            std::string::npos)
      << none.error().diagnostic.message;
  fs::remove_all(folder_ / "old");
  fs::remove_all(folder_ / "new");
  auto empty = find_shader_file(folder_.string(), "phong_vert.glsl", "vertex");
  ASSERT_FALSE(empty.has_value());
  EXPECT_NE(empty.error().diagnostic.message.find("no shader file at all"), std::string::npos)
      << empty.error().diagnostic.message;
  EXPECT_TRUE(empty.error().missing);
  EXPECT_FALSE(two.error().missing);  // there, twice: not missing, ambiguous
}

// A task may take several names for a stage (a framework's default_frag.glsl, the assignment's
// phong_frag.glsl): the folder's own file of the first name there wins, then any one below.
TEST_F(SubmissionFilesTest, ATaskThatTakesSeveralNamesFindsAnyOfThem) {
  const std::vector<std::string> names = {"phong_frag.glsl", "default_frag.glsl"};
  write("default_frag.glsl", "#version 330 core\n");
  EXPECT_EQ(find_shader_file(folder_.string(), names, "fragment").value(), "default_frag.glsl");
  write("phong_frag.glsl", "#version 330 core\n");
  EXPECT_EQ(find_shader_file(folder_.string(), names, "fragment").value(), "phong_frag.glsl");
  fs::remove(folder_ / "phong_frag.glsl");
  fs::remove(folder_ / "default_frag.glsl");
  fs::create_directories(folder_ / "hw3");
  std::ofstream(folder_ / "hw3" / "default_frag.glsl") << "#version 330 core\n";
  EXPECT_EQ(find_shader_file(folder_.string(), names, "fragment").value(), "hw3/default_frag.glsl");
  fs::remove_all(folder_ / "hw3");
  auto none = find_shader_file(folder_.string(), names, "fragment");
  ASSERT_FALSE(none.has_value());
  EXPECT_TRUE(none.error().missing);
  EXPECT_NE(none.error().diagnostic.message.find("the file phong_frag.glsl or default_frag.glsl is missing"),
            std::string::npos)
      << none.error().diagnostic.message;
}

}  // namespace
}  // namespace grader::runner

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

// What students upload is their whole project: the search finds the shaders however the folder
// is laid out, never looks where a submission cannot be, and says so when it stops short.
class ShaderSearch : public grader::support::TempFolderTest {
 protected:
  void SetUp() override {
    grader::support::TempFolderTest::SetUp();
    root_ = dir_;
  }
  void file(const fs::path& relative, const std::string& text = "#version 330 core\n") {
    fs::create_directories((root_ / relative).parent_path());
    std::ofstream(root_ / relative) << text;
  }
  fs::path root_;
};

TEST_F(ShaderSearch, AProjectWithItsGitFolderIsFoundWhateverTheOrderOfTheDirectory) {
  for (int i = 0; i < 6000; ++i) file(".git/objects/" + std::to_string(i % 60) + "/" + std::to_string(i), "");
  file("homework/phong_frag.glsl");
  auto found = find_shader_file(root_.string(), "phong_frag.glsl", "fragment");
  ASSERT_TRUE(found.has_value()) << found.error().diagnostic.message;
  EXPECT_EQ(*found, "homework/phong_frag.glsl");
}

TEST_F(ShaderSearch, ManyFilesBesideOrFiftyFoldersDeepAreNoReasonToMissIt) {
  for (int i = 0; i < 20000; ++i) file("a/b/" + std::to_string(i), "");
  file("a/b/phong_frag.glsl");
  auto beside = find_shader_file(root_.string(), "phong_frag.glsl", "fragment");
  ASSERT_TRUE(beside.has_value()) << beside.error().diagnostic.message;
  fs::remove_all(root_ / "a");
  std::string deep;
  for (int i = 0; i < 50; ++i) deep += "d" + std::to_string(i) + "/";
  file(deep + "phong_frag.glsl");
  auto deepest = find_shader_file(root_.string(), "phong_frag.glsl", "fragment");
  ASSERT_TRUE(deepest.has_value()) << deepest.error().diagnostic.message;
  EXPECT_EQ(*deepest, deep + "phong_frag.glsl");
}

// A stray copy where a submission never is (macOS's __MACOSX, .git, node_modules, an editor's
// hidden folder) is not a second candidate; a copy deeper down than the real one is not either.
TEST_F(ShaderSearch, StrayCopiesWhereNoSubmissionIsAreLeftOut) {
  file("hw3/phong_frag.glsl");
  file("__MACOSX/hw3/phong_frag.glsl");
  file(".git/phong_frag.glsl");
  file("node_modules/x/phong_frag.glsl");
  file(".vscode/phong_frag.glsl");
  file("hw3/backup/old/phong_frag.glsl");
  auto found = find_shader_file(root_.string(), "phong_frag.glsl", "fragment");
  ASSERT_TRUE(found.has_value()) << found.error().diagnostic.message;
  EXPECT_EQ(*found, "hw3/phong_frag.glsl");
}

TEST_F(ShaderSearch, ANameThatDiffersInCaseOrSpacesIsNamedAsTheNearMissItIs) {
  file("PHONG_FRAG.GLSL");
  file("src/phong_vert.glsl ");
  auto upper = find_shader_file(root_.string(), "phong_frag.glsl", "fragment");
  ASSERT_FALSE(upper.has_value());
  EXPECT_TRUE(upper.error().missing);
  EXPECT_NE(upper.error().diagnostic.message.find("holds PHONG_FRAG.GLSL, which differs only in upper and lower "
                                                  "case or in spaces at its ends: rename it to phong_frag.glsl"),
            std::string::npos)
      << upper.error().diagnostic.message;
  auto spaced = find_shader_file(root_.string(), "phong_vert.glsl", "vertex");
  ASSERT_FALSE(spaced.has_value());
  EXPECT_EQ(spaced.error().diagnostic.where.file, "phong_vert.glsl");
  EXPECT_NE(spaced.error().diagnostic.message.find("holds src/phong_vert.glsl , which"), std::string::npos)
      << spaced.error().diagnostic.message;
}

TEST_F(ShaderSearch, ALinkToAFolderIsNamedAndASearchCutShortSaysSo) {
  fs::create_directories(root_ / "elsewhere");
  std::ofstream(root_ / "elsewhere" / "phong_frag.glsl") << "#version 330 core\n";
  fs::create_directories(root_ / "sub");
  fs::create_directory_symlink(root_ / "elsewhere", root_ / "sub" / "shaders");
  auto linked = find_shader_file((root_ / "sub").string(), "phong_frag.glsl", "fragment");
  ASSERT_FALSE(linked.has_value());
  EXPECT_NE(linked.error().diagnostic.message.find("the grader follows no link to a folder, and the submission has "
                                                   "shaders"),
            std::string::npos)
      << linked.error().diagnostic.message;
  for (int i = 0; i < 50; ++i) file("big/many/" + std::to_string(i), "");
  file("big/many/z/phong_frag.glsl");
  SearchLimits small;
  small.entries = 20;
  const std::string big = (root_ / "big").string();
  auto cut = find_shader_file(big, std::vector<std::string>{"phong_frag.glsl"}, "fragment", small);
  ASSERT_FALSE(cut.has_value());
  EXPECT_NE(cut.error().diagnostic.message.find("The search stopped after 20 entries without reaching every folder: "
                                                "put the shader files at the top of the submission"),
            std::string::npos)
      << cut.error().diagnostic.message;
  // Within the default bounds it is found.
  EXPECT_TRUE(find_shader_file(big, "phong_frag.glsl", "fragment").has_value());
}

}  // namespace
}  // namespace grader::runner

namespace grader::runner {
namespace {

// A family's macro goes right after the #version line (comments may come before it), or at the
// top of a shader without one; nothing else moves.
// An uploaded shader (grader serve) never touches the disk: its text gets the checks a file's
// content gets, and its name, which a client chose, is made safe to show.
TEST(UploadedShader, ItsTextIsCheckedAsAFilesIs) {
  EXPECT_EQ(check_shader_text(kShader, "phong_frag.glsl", "fragment").value(), kShader);
  auto empty = check_shader_text("", "phong_frag.glsl", "fragment");
  ASSERT_FALSE(empty.has_value());
  EXPECT_EQ(empty.error().message, "phong_frag.glsl is empty");
  auto large = check_shader_text(std::string(kMaxShaderBytes + 1, '/'), "big.glsl", "vertex");
  ASSERT_FALSE(large.has_value());
  EXPECT_NE(large.error().message.find("big.glsl is 262,145 bytes"), std::string::npos) << large.error().message;
  EXPECT_EQ(large.error().stage, "vertex");
  EXPECT_EQ(large.error().where.file, "big.glsl");
  auto binary = check_shader_text(std::string("#version 330 core\nvoid main() {}\n\0\x7f", 35), "a.glsl", "vertex");
  ASSERT_FALSE(binary.has_value());
  EXPECT_NE(binary.error().message.find("not a text file"), std::string::npos);
  EXPECT_EQ(binary.error().where.line, 3);
  auto latin1 = check_shader_text("#version 330 core\n// caf\xe9\n", "a.glsl", "fragment");
  ASSERT_FALSE(latin1.has_value());
  EXPECT_NE(latin1.error().message.find("not UTF-8"), std::string::npos);
  EXPECT_EQ(latin1.error().where.line, 2);
}

TEST(UploadedShader, ItsNameIsTheLastPartOfThePathWithNothingThatCouldMisleadOrBreakAnOutput) {
  EXPECT_EQ(upload_name("phong.frag", "x.glsl"), "phong.frag");
  EXPECT_EQ(upload_name("C:\\Users\\ana\\hw3\\phong.frag", "x.glsl"), "phong.frag");
  EXPECT_EQ(upload_name("../../etc/passwd", "x.glsl"), "passwd");
  EXPECT_EQ(upload_name("a\nb\rc\td\x1b[31m.glsl", "x.glsl"), "a_b_c_d_[31m.glsl");
  EXPECT_EQ(upload_name("it's \"mine\" `x`.glsl", "x.glsl"), "it_s _mine_ _x_.glsl");
  EXPECT_EQ(upload_name("", "phong_frag.glsl"), "phong_frag.glsl");
  EXPECT_EQ(upload_name("dir/", "phong_frag.glsl"), "phong_frag.glsl");
  EXPECT_EQ(upload_name("..", "phong_frag.glsl"), "phong_frag.glsl");
  EXPECT_EQ(upload_name("caf\xe9.glsl", "phong_frag.glsl"), "phong_frag.glsl");  // Latin-1: not shown
  EXPECT_EQ(upload_name("\xc3\xa9t\xc3\xa9.glsl", "x.glsl"), "\xc3\xa9t\xc3\xa9.glsl");  // UTF-8 kept
  // At most 100 bytes, never cut inside a character.
  const std::string long_name = upload_name(std::string(99, 'a') + "\xc3\xa9" + std::string(50, 'b'), "x.glsl");
  EXPECT_EQ(long_name, std::string(99, 'a'));
  EXPECT_EQ(upload_name(std::string(300, 'z'), "x.glsl"), std::string(100, 'z'));
}

TEST(MistakeFiles, TheMacroGoesAfterTheVersionLine) {
  EXPECT_EQ(insert_after_version("// a comment\n#version 330 core\nvoid main() {}\n", "#define S 2.0\n"),
            "// a comment\n#version 330 core\n#define S 2.0\nvoid main() {}\n");
  EXPECT_EQ(insert_after_version("void main() {}\n", "#define S 2.0\n"), "#define S 2.0\nvoid main() {}\n");
  EXPECT_EQ(insert_after_version("#version 300 es", "#define S 2.0\n"), "#version 300 es\n#define S 2.0\n");
  // "#version" inside a comment is not the directive.
  EXPECT_EQ(insert_after_version("// see #version below\n#version 330 core\n", "#define S 1.0\n"),
            "// see #version below\n#version 330 core\n#define S 1.0\n");
}

}  // namespace
}  // namespace grader::runner
