// Tests for session/watch: a saved file changes the stamp, and the loop grades at once, again
// after each save, and stops when asked.
#include "session/watch.h"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "support/temp_folder.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

TEST(Watch, AStampChangesWhenAFileIsSavedOrAppears) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir);
  const std::string a = (dir / "a.glsl").string(), b = (dir / "b.glsl").string();
  std::ofstream(a) << "void main() {}";
  const std::string before = file_stamp({a, b});
  EXPECT_EQ(before, file_stamp({a, b}));
  EXPECT_NE(before.find("-/"), std::string::npos);  // b is not there
  std::ofstream(b) << "x";
  const std::string appeared = file_stamp({a, b});
  EXPECT_NE(appeared, before);
  std::ofstream(b) << "xy";
  EXPECT_NE(file_stamp({a, b}), appeared);
}

TEST(Watch, GradesAtOnceAgainAfterASaveAndStopsWhenAsked) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir);
  const std::string file = (dir / "frag.glsl").string();
  std::ofstream(file) << "1";
  volatile int stop = 0;
  std::atomic<int> graded{0};
  std::thread watcher([&] {
    watch_files(
        {file}, [&] { ++graded; }, &stop, std::chrono::milliseconds(5));
  });
  for (int i = 0; i < 400 && graded < 1; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(graded, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  EXPECT_EQ(graded, 1);  // nothing saved: not graded again
  std::ofstream(file) << "12";
  for (int i = 0; i < 400 && graded < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(graded, 2);
  stop = 1;
  watcher.join();
}

}  // namespace
}  // namespace grader::runner
