// Tests for classroom/image_writer: a worker's pictures written by the one writer process, without
// the worker ever loading OpenImageIO, and a failed write answered with its reason.
#include "classroom/image_writer.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/images.h"
#include "support/temp_folder.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

bool maps_hold(const std::string& library) {
  std::ifstream maps("/proc/self/maps");
  for (std::string line; std::getline(maps, line);)
    if (line.find(library) != std::string::npos) return true;
  return false;
}

TEST(ImageWriter, AWorkersPicturesAreWrittenThereAndOpenImageIOStaysOutOfTheWorker) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir);
  auto writer = ImageWriter::start();
  ASSERT_TRUE(writer.has_value()) << format_problem(writer.error());
  const pid_t worker = fork();
  if (worker == 0) {
    if (!(*writer)->use()) _exit(3);
    const std::vector<float> rgb(4 * 4 * 3, 0.5f);
    if (!report::write_image((dir / "a.png").string(), 4, 4, rgb)) _exit(4);
    // A failed write comes back with its reason, and the next one still works.
    auto failed = report::write_image((dir / "no-such-folder" / "b.png").string(), 4, 4, rgb);
    if (failed || failed.error().message.empty()) _exit(5);
    if (!report::write_image((dir / "c.exr").string(), 4, 4, rgb)) _exit(6);
    if (maps_hold("libOpenImageIO")) _exit(7);
    _exit(0);
  }
  int status = 0;
  waitpid(worker, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_GT(fs::file_size(dir / "a.png"), 0u);
  EXPECT_GT(fs::file_size(dir / "c.exr"), 0u);
  EXPECT_FALSE(maps_hold("libOpenImageIO"));  // nor in the process that started the writer
  writer->reset();
}

}  // namespace
}  // namespace grader::runner
