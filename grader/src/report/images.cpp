#include "report/images.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include "images/image_module.h"

namespace grader::report {
namespace {

namespace fs = std::filesystem;

fs::path executable_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self.parent_path();
}

// Finds and loads the module once: $GRADER_IMAGES_MODULE, else beside the executable (where
// the build puts it) or in ../lib/grader (an installed tree).
std::expected<GraderWriteImageFn, std::string> load_writer() {
  static std::once_flag once;
  static GraderWriteImageFn writer = nullptr;
  static std::string error;
  std::call_once(once, [] {
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("GRADER_IMAGES_MODULE")) candidates.emplace_back(env);
    const fs::path here = executable_dir();
    candidates.push_back(here / "grader_images.so");
    candidates.push_back(here / "../lib/grader/grader_images.so");
    for (const fs::path& candidate : candidates) {
      std::error_code ec;
      if (!fs::exists(candidate, ec)) continue;
      void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        error = dlerror();
        continue;
      }
      writer = reinterpret_cast<GraderWriteImageFn>(dlsym(handle, kGraderWriteImageSymbol));
      if (writer != nullptr) return;
      error = "the image module lacks " + std::string(kGraderWriteImageSymbol);
    }
    if (error.empty()) error = "the image module grader_images.so was not found";
  });
  if (writer == nullptr) return std::unexpected(error);
  return writer;
}

std::string file_name(std::string text) {
  for (char& c : text)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '-';
  return text;
}

std::vector<float> rgb_of(const Image& image) {
  std::vector<float> rgb(image.pixel_count() * 3);
  for (std::size_t i = 0; i < image.pixel_count(); ++i)
    for (std::size_t c = 0; c < 3; ++c) rgb[i * 3 + c] = image.rgba[i * 4 + c];
  return rgb;
}

}  // namespace

std::expected<void, std::string> write_image(const std::string& path, int width, int height,
                                             const std::vector<float>& rgb) {
  auto writer = load_writer();
  if (!writer) return std::unexpected(writer.error());
  char error[512] = {0};
  if ((*writer)(path.c_str(), width, height, 3, rgb.data(), error, sizeof error) != 0)
    return std::unexpected(std::string(error));
  return {};
}

std::expected<void, std::string> write_renders(const std::string& dir, const spec::Task& task,
                                               const std::vector<judge::SetupRenders>& renders) {
  for (const judge::SetupRenders& setup : renders) {
    const fs::path folder = fs::path(dir) / file_name(setup.label);
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec) return std::unexpected("cannot create " + folder.string());
    for (const judge::PassRender& pass : setup.passes) {
      const std::string stem = file_name(pass.pass.name);
      for (auto [image, who] :
           {std::pair{&pass.reference, "reference"}, std::pair{&pass.submission, "submission"}}) {
        const std::vector<float> rgb = rgb_of(*image);
        const std::string base = (folder / (stem + "_" + who)).string();
        if (auto ok = write_image(base + ".exr", image->width, image->height, rgb); !ok) return ok;
        if (pass.pass.kind == plan::PassKind::full)
          if (auto ok = write_image(base + ".png", image->width, image->height, rgb); !ok) return ok;
      }
      const spec::JudgedTerm* judged =
          pass.pass.kind == plan::PassKind::isolated ? task.judged(pass.pass.terms.front()) : nullptr;
      const std::vector<float> tolerance = judge::tolerance_image(
          pass.reference, judged ? judged->tolerance : task.tolerance, pass.sensitivity);
      std::vector<float> rgb(tolerance.size() * 3);
      for (std::size_t i = 0; i < tolerance.size(); ++i)
        rgb[i * 3] = rgb[i * 3 + 1] = rgb[i * 3 + 2] = tolerance[i];
      if (auto ok = write_image((folder / (stem + "_tolerance.exr")).string(), pass.reference.width,
                                pass.reference.height, rgb);
          !ok)
        return ok;
    }
  }
  return {};
}

}  // namespace grader::report
