// Tests for report/images' encoder hook: write_image hands each file to the encoder that is set
// (as classroom/image_writer does in a worker), still whole or not at all, and an empty one
// encodes here again; the pixels script; the renders' files kept in memory (MemoryFiles, for
// `serve`) are the bytes a folder gets.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <zlib.h>

#include "report/images.h"
#include "support/files.h"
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

// Runs `body` in a child process and gives its exit status (-1: it did not exit): the image
// module is loaded there, never in the test's process (tests/classroom/image_writer_test checks
// that a process that only starts the writer holds none of OpenImageIO).
int in_child(const std::function<int()>& body) {
  const pid_t child = fork();
  if (child == 0) _exit(body());
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A picture with something in it: a gradient, values beyond 1 and below 0 (clamped), a NaN.
std::vector<float> test_picture(int w, int h) {
  std::vector<float> rgb(static_cast<std::size_t>(w) * h * 3);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<float>(i % 97) / 64.0f - 0.25f;
  rgb[4] = std::numeric_limits<float>::quiet_NaN();
  return rgb;
}

TEST(ReportImages, APngEncodedInMemoryHasTheBytesOfTheFileWriteImageWrites) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  const int w = 37, h = 23;
  const std::vector<float> rgb = test_picture(w, h);
  EXPECT_EQ(in_child([&] {
              set_image_encoder({});
              set_png_encoder({});
              const Result<std::string> bytes = encode_png(w, h, rgb);
              if (!bytes) return 1;
              if (!write_image((dir / "folder.png").string(), w, h, rgb)) return 2;
              std::ofstream((dir / "memory.bin"), std::ios::binary) << *bytes;
              return 0;
            }),
            0);
  const std::string file = support::read_file(dir / "folder.png");
  const std::string memory = support::read_file(dir / "memory.bin");
  EXPECT_EQ(memory.rfind("\x89PNG\r\n\x1a\n", 0), 0u) << "a PNG's signature";
  EXPECT_GT(memory.size(), 100u);
  EXPECT_TRUE(memory == file) << "in memory " << memory.size() << " bytes, the file " << file.size();
  // Nothing else was written: no file for the bytes in memory, no temporary left.
  EXPECT_EQ(support::files_under(dir).size(), 2u);
}

TEST(ReportImages, MemoryFilesKeepPngsThroughTheEncoderSetAndRefuseAnExr) {
  std::vector<std::string> asked;
  set_png_encoder([&](int width, int height, const std::vector<float>& rgb) -> Result<std::string> {
    asked.push_back(std::to_string(width) + "x" + std::to_string(height) + ":" + std::to_string(rgb.size()));
    if (width == 1) return fail("refused");
    return std::string("png of ") + asked.back();
  });
  MemoryFiles files;
  const std::vector<float> rgb(4 * 2 * 3, 0.5f);
  ASSERT_TRUE(files.image("s-l/full_reference.png", 4, 2, rgb).has_value());
  ASSERT_TRUE(files.text("s-l/full_pixels.js", "script").has_value());
  const auto exr = files.image("s-l/full_reference.exr", 4, 2, rgb);
  ASSERT_FALSE(exr.has_value());
  EXPECT_NE(exr.error().message.find("PNG pictures only"), std::string::npos) << exr.error().message;
  const auto refused = files.image("s-l/full_submission.png", 1, 1, {0, 0, 0});
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().message, "refused");
  EXPECT_EQ(asked, (std::vector<std::string>{"4x2:24", "1x1:3"})) << "an EXR is refused before it is encoded";
  EXPECT_EQ(files.files(), (std::map<std::string, std::string>{{"s-l/full_reference.png", "png of 4x2:24"},
                                                               {"s-l/full_pixels.js", "script"}}));
  ASSERT_NE(files.find("s-l/full_pixels.js"), nullptr);
  EXPECT_EQ(*files.find("s-l/full_pixels.js"), "script");
  EXPECT_EQ(files.find("s-l/full_submission.png"), nullptr);
  // Without one, encoded here again (in a child: the module stays out of this process).
  EXPECT_EQ(in_child([&] {
              set_png_encoder({});
              const Result<std::string> bytes = png_bytes(4, 2, rgb);
              return bytes && bytes->rfind("\x89PNG", 0) == 0 && asked.size() == 2 ? 0 : 1;
            }),
            0);
  set_png_encoder({});
}

// Two setups' renders, as a session judges them: the whole picture and the diffuse term alone,
// with a comparison that failed some pixels.
struct TestRenders {
  spec::Task task;
  std::vector<judge::SetupRenders> renders;
  std::vector<judge::SetupJudgement> judgements;
  TestRenders() {
    const int w = 9, h = 7;
    for (const char* scene : {"sphere", "torus"}) {
      Image reference(w, h), submission(w, h);
      for (int i = 0; i < w * h; ++i) {
        reference.covered[i] = submission.covered[i] = (i % 5) != 0;
        for (int k = 0; k < 3; ++k) {
          reference.rgba[i * 4 + k] = static_cast<float>((i + k) % 11) / 10.0f;
          submission.rgba[i * 4 + k] = static_cast<float>((i * 3 + k) % 13) / 10.0f;
        }
      }
      judge::SetupRenders setup{{scene, "key"}, {}};
      setup.passes.emplace_back(plan::Pass{plan::PassKind::full, {}, "full"}, reference, submission);
      setup.passes.emplace_back(plan::Pass{plan::PassKind::isolated, {spec::Term::diffuse}, "diffuse"},
                                reference, submission);
      renders.push_back(std::move(setup));
      judge::SetupJudgement judgement;
      judgement.name = {scene, "key"};
      judgement.full.excess.assign(static_cast<std::size_t>(w) * h, 0.0f);
      judgement.full.excess[3] = 2.0f;
      judge::TermCheck diffuse;
      diffuse.term = spec::Term::diffuse;
      diffuse.comparison.excess.assign(static_cast<std::size_t>(w) * h, -5.0f);
      judgement.terms.push_back(diffuse);
      judgements.push_back(std::move(judgement));
    }
  }
};

TEST(ReportImages, RendersWrittenIntoMemoryAreTheFolderFilesPathForPathByteForByte) {
  const grader::support::ScopedTestFolder dir_folder;
  const fs::path& dir = dir_folder.path();
  TestRenders given;
  ImageOptions options;
  options.readout = {{{"sphere", "key"}, "full"}, {{"torus", "key"}, "diffuse"}};
  EXPECT_EQ(in_child([&] {
              set_image_encoder({});
              set_png_encoder({});
              const auto in_folder = write_renders((dir / "folder").string(), given.task, given.renders,
                                                   given.judgements, options);
              MemoryFiles memory;
              const auto in_memory =
                  write_renders(memory, given.task, given.renders, given.judgements, options);
              if (!in_folder || !in_memory) return 1;
              if (in_folder->setups != in_memory->setups || in_folder->passes != in_memory->passes) return 2;
              // What memory holds, laid out as files for the test's process to compare.
              for (const auto& [path, bytes] : memory.files()) {
                fs::create_directories((dir / "memory" / path).parent_path());
                std::ofstream(dir / "memory" / path, std::ios::binary) << bytes;
              }
              return 0;
            }),
            0);
  const auto folder = support::files_under(dir / "folder"), memory = support::files_under(dir / "memory");
  std::vector<std::string> folder_paths, memory_paths;
  for (const auto& [path, bytes] : folder) folder_paths.push_back(path);
  for (const auto& [path, bytes] : memory) memory_paths.push_back(path);
  EXPECT_EQ(memory_paths, folder_paths);
  // 2 setups x 2 passes x 4 pictures, and the 2 pixels scripts asked for.
  EXPECT_EQ(folder_paths.size(), 18u);
  EXPECT_TRUE(folder.count(pixel_data_path({"torus", "key"}, "diffuse")));
  EXPECT_TRUE(folder.count(image_path({"sphere", "key"}, "diffuse", "difference")));
  for (const auto& [path, bytes] : folder) {
    SCOPED_TRACE(path);
    ASSERT_TRUE(memory.count(path));
    EXPECT_TRUE(memory.at(path) == bytes)
        << "in memory " << memory.at(path).size() << " bytes, the file " << bytes.size();
    if (path.ends_with(".png")) {
      EXPECT_EQ(bytes.rfind("\x89PNG\r\n\x1a\n", 0), 0u);
    }
  }
}

TEST(ReportImages, RendersWithExrAreRefusedInMemoryAndSaySo) {
  TestRenders given;
  ImageOptions options;
  options.exr = true;
  set_png_encoder(
      [](int, int, const std::vector<float>&) -> Result<std::string> { return std::string("png"); });
  MemoryFiles memory;
  const auto written = write_renders(memory, given.task, given.renders, given.judgements, options);
  set_png_encoder({});
  ASSERT_FALSE(written.has_value());
  EXPECT_NE(written.error().message.find("sphere-key/full_reference.exr"), std::string::npos)
      << written.error().message;
  EXPECT_NE(written.error().message.find("PNG pictures only"), std::string::npos);
}

}  // namespace
}  // namespace grader::report
