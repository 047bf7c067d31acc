// A test's own folder under the system's temporary folder: named for the process and the test
// (ctest runs tests in parallel processes, and a parameterised test's name holds its value),
// empty when the test starts and removed when it ends. A fixture derives from TempFolderTest and
// writes under dir_; one that sets up more calls TempFolderTest::SetUp() first. A test with no
// fixture holds a ScopedTestFolder instead.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace grader::support {

// The running test's folder, made empty: grader-test-<pid>-<suite>-<test>.
inline std::filesystem::path fresh_test_folder() {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "grader-test-" + std::to_string(::getpid());
  if (test != nullptr) name += std::string("-") + test->test_suite_name() + "-" + test->name();
  std::replace_if(name.begin(), name.end(), [](char c) { return c == '/' || c == ' '; }, '_');
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// The same for one test that has no fixture: the folder while it is in scope.
class ScopedTestFolder {
 public:
  ScopedTestFolder() : path_(fresh_test_folder()) {}
  ~ScopedTestFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScopedTestFolder(const ScopedTestFolder&) = delete;
  ScopedTestFolder& operator=(const ScopedTestFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

class TempFolderTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = fresh_test_folder(); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

}  // namespace grader::support
