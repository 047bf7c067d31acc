// Tests for report/images' encoder hook: write_image hands each file to the encoder that is set
// (as classroom/image_writer does in a worker), still whole or not at all, and an empty one
// encodes here again.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include "report/images.h"
#include "support/temp_folder.h"

namespace grader::report {
namespace {

namespace fs = std::filesystem;

// The planes of a pixels script, unpacked as the page's script does (base64, zlib, the rows'
// differences added up).
std::vector<unsigned char> unpack_pixels(const std::string& script, int w, int h) {
  const std::size_t from = script.find("z: \"") + 4, to = script.find('"', from);
  const std::string text = script.substr(from, to - from);
  std::string packed;
  int bits = 0, value = 0;
  for (char c : text) {
    const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const std::size_t at = alphabet.find(c);
    if (at == std::string::npos) continue;  // '='
    value = value << 6 | static_cast<int>(at);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      packed += static_cast<char>((value >> bits) & 0xFF);
    }
  }
  std::vector<unsigned char> planes(static_cast<std::size_t>(w) * h * kPixelPlanes + 1);
  uLongf size = planes.size();
  EXPECT_EQ(uncompress(planes.data(), &size, reinterpret_cast<const Bytef*>(packed.data()), packed.size()), Z_OK);
  EXPECT_EQ(size, static_cast<uLongf>(w) * h * kPixelPlanes) << "exactly nine planes";
  planes.resize(size);
  for (std::size_t row = 0; row < planes.size() / static_cast<std::size_t>(w); ++row)
    for (int x = 1; x < w; ++x)
      planes[row * w + x] = static_cast<unsigned char>(planes[row * w + x] + planes[row * w + x - 1]);
  return planes;
}

TEST(ReportImages, ThePixelsScriptHoldsWhatThePicturesShowAndTheTolerance) {
  const int w = 3, h = 2, n = w * h;
  Image reference(w, h), submission(w, h);
  for (int i = 0; i < n; ++i) {
    reference.covered[i] = i != 5;  // the last pixel is background
    submission.covered[i] = 1;
    for (int k = 0; k < 3; ++k) {
      reference.rgba[i * 4 + k] = 0.1f * static_cast<float>(i + k);
      submission.rgba[i * 4 + k] = 1.0f - 0.1f * static_cast<float>(i);
    }
  }
  submission.rgba[1 * 4 + 2] = std::numeric_limits<float>::quiet_NaN();  // pixel 1 of yours: NaN
  submission.rgba[2 * 4 + 0] = 7.0f;                                     // clamped as a display shows it
  const std::vector<float> tolerance = {0.0f, 0.01f, 0.02f, 0.1f, 0.25f, 3.0f};
  const judge::PassRender pass(plan::Pass{plan::PassKind::full, {}, "full"}, reference, submission);
  const Result<std::string> script = pixel_data_script({"sphere", "key"}, pass, tolerance);
  ASSERT_TRUE(script.has_value()) << script.error().message;
  EXPECT_EQ(script->rfind("(window.graderPixels = window.graderPixels || {})[\"sphere-key/full\"] = {w: 3, h: 2, z: \"", 0), 0u)
      << *script;
  const std::vector<unsigned char> p = unpack_pixels(*script, w, h);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(n) * kPixelPlanes);
  auto at = [&](int plane, int i) { return static_cast<int>(p[static_cast<std::size_t>(plane * n + i)]); };
  for (int i = 0; i < n; ++i) {
    SCOPED_TRACE(i);
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(at(k, i), i == 5 ? 0 : static_cast<int>(std::lround(std::min(1.0f, 0.1f * static_cast<float>(i + k)) * 255)));
    EXPECT_EQ(at(3, i), i == 5 ? 0 : 255);
    EXPECT_EQ(at(7, i), i == 1 ? 1 : 255);
    EXPECT_EQ(at(8, i), static_cast<int>(std::lround(std::min(tolerance[i], 0.25f) * 1020)));
  }
  EXPECT_EQ(at(4, 0), 255);
  EXPECT_EQ(at(4, 2), 255) << "7 is shown as 1";
  EXPECT_EQ(at(4, 3), static_cast<int>(std::lround(0.7f * 255)));
  EXPECT_EQ(at(6, 1), 0) << "a NaN channel is 0, its state says so";
}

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
