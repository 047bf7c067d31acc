// Tests for report/images' encoder hook: write_image hands each file to the encoder that is set
// (as classroom/image_writer does in a worker), still whole or not at all, and an empty one
// encodes here again.
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "report/images.h"
#include "support/temp_folder.h"

namespace grader::report {
namespace {

namespace fs = std::filesystem;

TEST(ReportImages, WriteImageGoesThroughTheEncoderSetAndIsWholeOrNothing) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  fs::create_directories(dir);
  std::vector<std::string> asked;
  set_image_encoder(
      [&](const std::string& path, int width, int height, const std::vector<float>& rgb) -> Result<void> {
        asked.push_back(path);
        if (width == 1) return fail("refused");
        std::ofstream(path) << width << "x" << height << ":" << rgb.size();
        return {};
      });
  const std::vector<float> rgb(4 * 2 * 3, 0.5f);
  ASSERT_TRUE(write_image((dir / "a.png").string(), 4, 2, rgb).has_value());
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_NE(asked[0], (dir / "a.png").string());  // a temporary, renamed once whole
  std::ifstream in(dir / "a.png");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "4x2:24");
  auto failed = write_image((dir / "b.png").string(), 1, 1, {0, 0, 0});
  ASSERT_FALSE(failed.has_value());
  EXPECT_EQ(failed.error().message, "refused");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // a.png only
  // Without one, encoded here again (in a child: the module stays out of this process).
  const pid_t child = fork();
  if (child == 0) {
    set_image_encoder({});
    _exit(write_image((dir / "c.png").string(), 4, 2, rgb) && asked.size() == 2 ? 0 : 1);
  }
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_GT(fs::file_size(dir / "c.png"), 0u);
  set_image_encoder({});
}

}  // namespace
}  // namespace grader::report
