// Tests for classroom/image_writer: a worker's pictures written by the one writer process, without
// the worker ever loading OpenImageIO, and a failed write answered with its reason; a picture
// kept in memory encoded there and its bytes sent back.
#include "classroom/image_writer.h"

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/images.h"
#include "support/files.h"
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

TEST(ImageWriter, APictureKeptInMemoryComesBackWithTheBytesEncodedInTheWorkerItself) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  auto writer = ImageWriter::start();
  ASSERT_TRUE(writer.has_value()) << format_problem(writer.error());
  const int w = 13, h = 9;
  std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>(i % 29) / 20.0f;
  const pid_t worker = fork();
  if (worker == 0) {
    if (!(*writer)->use()) _exit(3);
    const Result<std::string> sent_back = report::png_bytes(w, h, rgb);
    if (!sent_back || sent_back->empty()) _exit(4);
    // A request that cannot be one is refused with its reason, and the connection still works.
    auto refused = report::png_bytes(w, h, {0.5f});
    if (refused || refused.error().message.find("13 x 9") == std::string::npos) _exit(5);
    if (!report::write_image((dir / "file.png").string(), w, h, rgb)) _exit(6);
    const Result<std::string> again = report::png_bytes(w, h, rgb);
    if (!again || *again != *sent_back) _exit(7);
    if (maps_hold("libOpenImageIO")) _exit(8);  // all of it went through the writer
    // The same picture encoded here, in memory, without the writer.
    report::set_png_encoder({});
    const Result<std::string> here = report::png_bytes(w, h, rgb);
    if (!here || !maps_hold("libOpenImageIO")) _exit(9);
    std::ofstream(dir / "sent_back.bin", std::ios::binary) << *sent_back;
    std::ofstream(dir / "here.bin", std::ios::binary) << *here;
    _exit(0);
  }
  int status = 0;
  waitpid(worker, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  const std::string sent_back = support::read_file(dir / "sent_back.bin");
  EXPECT_EQ(sent_back.rfind("\x89PNG\r\n\x1a\n", 0), 0u);
  EXPECT_TRUE(sent_back == support::read_file(dir / "here.bin")) << "the writer's bytes are the worker's own";
  EXPECT_TRUE(sent_back == support::read_file(dir / "file.png")) << "and the file's the writer writes";
  writer->reset();
}

}  // namespace
}  // namespace grader::runner
