#include "report/images.h"

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <utility>

#include <zlib.h>

#include "core/install_paths.h"
#include "images/image_module.h"
#include "report/json.h"
#include "report/markup.h"

namespace grader::report {
namespace {

namespace fs = std::filesystem;

// The module's entry points; `encode` is null in a module older than its in-memory writer.
struct ImageModule {
  GraderWriteImageFn write = nullptr;
  GraderEncodeImageFn encode = nullptr;
};

// Finds and loads the module once: $GRADER_IMAGES_MODULE, else beside the executable (where
// the build puts it) or where an installed tree keeps it (core/install_paths.h).
Result<ImageModule> load_module() {
  static std::once_flag once;
  static ImageModule module;
  static std::string error;
  std::call_once(once, [] {
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("GRADER_IMAGES_MODULE")) candidates.emplace_back(env);
    const fs::path here = executable_dir();
    candidates.push_back(here / "grader_images.so");
    candidates.push_back(installed_module_dir() / "grader_images.so");
    for (const fs::path& candidate : candidates) {
      std::error_code ec;
      if (!fs::exists(candidate, ec)) continue;
      void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        error = dlerror();
        continue;
      }
      module.write = reinterpret_cast<GraderWriteImageFn>(dlsym(handle, kGraderWriteImageSymbol));
      if (module.write != nullptr) {
        module.encode = reinterpret_cast<GraderEncodeImageFn>(dlsym(handle, kGraderEncodeImageSymbol));
        return;
      }
      error = "the image module lacks " + std::string(kGraderWriteImageSymbol);
    }
    if (error.empty()) error = "the image module grader_images.so was not found";
  });
  if (module.write == nullptr) return fail(error);
  return module;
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

// What write_image encodes through (set_image_encoder); empty: encode_image.
ImageEncoder& image_encoder() {
  static ImageEncoder encoder;
  return encoder;
}

// What png_bytes encodes through (set_png_encoder); empty: encode_png.
PngEncoder& png_encoder() {
  static PngEncoder encoder;
  return encoder;
}

}  // namespace

Result<void> encode_image(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  auto module = load_module();
  if (!module) return std::unexpected(module.error());
  char error[512] = {0};
  if (module->write(path.c_str(), width, height, 3, rgb.data(), error, sizeof error) != 0)
    return fail(std::string(error));
  return {};
}

Result<std::string> encode_png(int width, int height, const std::vector<float>& rgb) {
  auto module = load_module();
  if (!module) return std::unexpected(module.error());
  if (module->encode == nullptr)
    return fail("the image module lacks " + std::string(kGraderEncodeImageSymbol) +
                " (it is older than this grader), so it cannot encode a picture into memory");
  std::string bytes;
  char error[512] = {0};
  const GraderImageBytesFn take = [](void* context, const unsigned char* data, std::size_t size) {
    static_cast<std::string*>(context)->assign(reinterpret_cast<const char*>(data), size);
  };
  if (module->encode("png", width, height, 3, rgb.data(), take, &bytes, error, sizeof error) != 0)
    return fail(std::string(error));
  return bytes;
}

void set_png_encoder(PngEncoder encoder) { png_encoder() = std::move(encoder); }

Result<std::string> png_bytes(int width, int height, const std::vector<float>& rgb) {
  const PngEncoder& encoder = png_encoder();
  return encoder ? encoder(width, height, rgb) : encode_png(width, height, rgb);
}

void set_image_encoder(ImageEncoder encoder) { image_encoder() = std::move(encoder); }

Result<void> write_image(const std::string& path, int width, int height, const std::vector<float>& rgb) {
  // As the reports are written: a run that is killed leaves no half picture.
  return write_atomically(path, [&](const std::string& temporary) {
    const ImageEncoder& encoder = image_encoder();
    return encoder ? encoder(temporary, width, height, rgb) : encode_image(temporary, width, height, rgb);
  });
}

std::string setup_folder(const spec::SetupName& setup) {
  return file_name(setup.scene) + "-" + file_name(setup.light);
}

std::string image_path(const spec::SetupName& setup, const std::string& pass, const std::string& kind,
                       const std::string& extension) {
  return setup_folder(setup) + "/" + file_name(pass) + "_" + kind + "." + extension;
}

std::vector<float> difference_heat_map(const Image& reference, const Image& submission,
                                       const std::vector<float>& excess) {
  auto mix = [](const Rgb& a, const Rgb& b, float t) {
    return Rgb{a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
  };
  std::vector<float> rgb(reference.pixel_count() * 3);
  for (std::size_t i = 0; i < reference.pixel_count(); ++i) {
    const bool r = reference.covered[i] != 0, s = i < submission.pixel_count() && submission.covered[i] != 0;
    Rgb c = kHeatEmpty;
    if (r != s) {
      c = kHeatMisplaced;
    } else if (r) {
      const float e = i < excess.size() ? excess[i] : 0.0f;
      if (std::isnan(e)) {
        c = kHeatNonFinite;
      } else if (e != 0.0f) {
        const float t = std::clamp(std::log2(std::abs(e)) / 4.0f, 0.0f, 1.0f);
        c = e > 0 ? mix(kHeatBrighter, kHeatMuchBrighter, t) : mix(kHeatDarker, kHeatMuchDarker, t);
      } else {
        float luminance = 0;
        for (std::size_t k = 0; k < 3; ++k) {
          const float v = reference.rgba[i * 4 + k];
          luminance += (std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f) / 3.0f;
        }
        c = mix(kHeatMatchDark, kHeatMatchLight, luminance);
      }
    }
    for (std::size_t k = 0; k < 3; ++k) rgb[i * 3 + k] = c[k];
  }
  return rgb;
}

std::string css_colour(const Rgb& colour) {
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", static_cast<unsigned>(std::lround(colour[0] * 255)),
                static_cast<unsigned>(std::lround(colour[1] * 255)),
                static_cast<unsigned>(std::lround(colour[2] * 255)));
  return text;
}

std::vector<float> tolerance_picture(const std::vector<float>& tolerance) {
  const float tightest = tolerance.empty() ? 0.0f : *std::min_element(tolerance.begin(), tolerance.end());
  std::vector<float> rgb(tolerance.size() * 3);
  for (std::size_t i = 0; i < tolerance.size(); ++i) {
    const float open = std::max(0.0f, tolerance[i] - tightest);
    rgb[i * 3] = rgb[i * 3 + 1] = rgb[i * 3 + 2] = std::sqrt(std::min(open / 0.25f, 1.0f));
  }
  return rgb;
}

std::string pixel_data_key(const spec::SetupName& setup, const std::string& pass) {
  return setup_folder(setup) + "/" + file_name(pass);
}

std::vector<std::pair<spec::SetupName, std::string>> readout_passes(const std::vector<Finding>& findings) {
  std::vector<std::pair<spec::SetupName, std::string>> out;
  auto add = [&](const spec::SetupName& setup, const std::string& pass) {
    const std::pair<spec::SetupName, std::string> item{setup, pass};
    if (std::find(out.begin(), out.end(), item) == out.end()) out.push_back(item);
  };
  for (const Finding& finding : findings) {
    if (finding.severity != Severity::error || finding.scene.empty()) continue;
    add(finding.scene, "full");
    if (finding.term && *finding.term != spec::Term::geometry)
      add(finding.scene, spec::term_name(*finding.term));
  }
  return out;
}

std::string pixel_data_path(const spec::SetupName& setup, const std::string& pass) {
  return pixel_data_key(setup, pass) + "_pixels.js";
}

// What write_renders' pixel_data_path script holds for one pass (images.h says the layout):
// nine planes of a byte a pixel, each row stored as differences from the pixel on its left
// (the smooth shading of a lit object is then mostly small numbers, as in PNG's Sub filter),
// compressed with zlib. Colour where nothing is covered is 0, so the background costs nothing.
// A 128 x 128 pass: 147 KB of bytes, about 5 to 10 KB written.
Result<std::string> pixel_data_script(const spec::SetupName& setup, const judge::PassRender& pass,
                                      const std::vector<float>& tolerance) {
  const Image& ref = pass.reference;
  const std::size_t n = ref.pixel_count();
  std::string planes(n * kPixelPlanes, '\0');
  auto plane = [&](std::size_t index) { return planes.data() + index * n; };
  auto colours = [&](const Image& image, std::size_t first) {
    for (std::size_t i = 0; i < n; ++i) {
      bool finite = true;
      for (std::size_t k = 0; k < 3; ++k) finite = finite && std::isfinite(image.rgba[i * 4 + k]);
      const bool covered = image.covered[i];
      for (std::size_t k = 0; k < 3; ++k) {
        const float v = image.rgba[i * 4 + k];
        plane(first + k)[i] =
            static_cast<char>(covered && std::isfinite(v) ? std::lround(std::clamp(v, 0.0f, 1.0f) * 255) : 0);
      }
      plane(first + 3)[i] = static_cast<char>(!covered ? 0 : finite ? 255 : 1);
    }
  };
  colours(ref, 0);
  colours(pass.submission, 4);
  for (std::size_t i = 0; i < n && i < tolerance.size(); ++i)
    plane(8)[i] = static_cast<char>(std::lround(std::clamp(tolerance[i], 0.0f, 0.25f) * 1020));
  // Each row as differences from the left (mod 256), from the right end so each step reads
  // the pixel before it unchanged.
  const auto w = static_cast<std::size_t>(ref.width);
  for (std::size_t row = 0; w > 0 && row < planes.size() / w; ++row)
    for (std::size_t x = w - 1; x > 0; --x)
      planes[row * w + x] = static_cast<char>(static_cast<unsigned char>(planes[row * w + x]) -
                                              static_cast<unsigned char>(planes[row * w + x - 1]));
  uLongf size = compressBound(static_cast<uLong>(planes.size()));
  std::string packed(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(packed.data()), &size, reinterpret_cast<const Bytef*>(planes.data()),
                static_cast<uLong>(planes.size()), Z_BEST_COMPRESSION) != Z_OK)
    return fail("zlib could not compress the pixels of " + pixel_data_key(setup, pass.pass.name) + " (out of memory?)");
  packed.resize(size);
  return "(window.graderPixels = window.graderPixels || {})[\"" + pixel_data_key(setup, pass.pass.name) +
         "\"] = {w: " + std::to_string(ref.width) + ", h: " + std::to_string(ref.height) + ", z: \"" +
         base64(packed) + "\"};\n";
}

Result<void> FolderFiles::image(const std::string& path, int width, int height,
                                const std::vector<float>& rgb) {
  const fs::path file = fs::path(dir_) / path;
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) return fail("cannot create " + file.parent_path().string());
  return write_image(file.string(), width, height, rgb);
}

Result<void> FolderFiles::text(const std::string& path, const std::string& content) {
  return write_file_atomically((fs::path(dir_) / path).string(), content);
}

Result<void> MemoryFiles::image(const std::string& path, int width, int height,
                                const std::vector<float>& rgb) {
  if (!path.ends_with(".png"))
    return fail("cannot keep " + path +
                " in memory: the in-memory report holds PNG pictures only (EXR "
                "files are written to a folder, check --out DIR --exr)");
  Result<std::string> bytes = png_bytes(width, height, rgb);
  if (!bytes) return std::unexpected(bytes.error());
  files_[path] = std::move(*bytes);
  return {};
}

Result<void> MemoryFiles::text(const std::string& path, const std::string& content) {
  files_[path] = content;
  return {};
}

const std::string* MemoryFiles::find(const std::string& path) const {
  const auto found = files_.find(path);
  return found == files_.end() ? nullptr : &found->second;
}

Result<WrittenImages> write_renders(const std::string& dir, const spec::Task& task,
                                    const std::vector<judge::SetupRenders>& renders,
                                    const std::vector<judge::SetupJudgement>& judgements,
                                    const ImageOptions& options) {
  FolderFiles folder(dir);
  return write_renders(folder, task, renders, judgements, options);
}

Result<WrittenImages> write_renders(RenderSink& files, const spec::Task& task,
                                    const std::vector<judge::SetupRenders>& renders,
                                    const std::vector<judge::SetupJudgement>& judgements,
                                    const ImageOptions& options) {
  WrittenImages written;
  for (std::size_t s = 0; s < renders.size(); ++s) {
    const judge::SetupRenders& setup = renders[s];
    if (!options.setups.empty() &&
        std::find(options.setups.begin(), options.setups.end(), setup.name) == options.setups.end())
      continue;
    const judge::SetupJudgement* judgement = s < judgements.size() ? &judgements[s] : nullptr;
    written.setups.push_back(setup.name);
    for (const judge::PassRender& pass : setup.passes) {
      if (!options.passes.empty() &&
          std::find(options.passes.begin(), options.passes.end(), pass.pass.name) == options.passes.end())
        continue;
      const int w = pass.reference.width, h = pass.reference.height;
      auto image = [&](const char* kind, const char* extension, const std::vector<float>& rgb) {
        return files.image(image_path(setup.name, pass.pass.name, kind, extension), w, h, rgb);
      };
      for (auto [render, who] :
           {std::pair{&pass.reference, "reference"}, std::pair{&pass.submission, "submission"}}) {
        const std::vector<float> rgb = rgb_of(*render);
        if (auto ok = image(who, "png", rgb); !ok) return std::unexpected(ok.error());
        if (options.exr)
          if (auto ok = image(who, "exr", rgb); !ok) return std::unexpected(ok.error());
      }
      // The comparison that judged this pass; pairs are judged inside judge_setup only.
      const judge::Comparison* comparison = nullptr;
      if (judgement != nullptr) {
        if (pass.pass.kind == plan::PassKind::full) comparison = &judgement->full;
        if (pass.pass.kind == plan::PassKind::dark) comparison = &judgement->dark;
        if (pass.pass.kind == plan::PassKind::isolated)
          for (const judge::TermCheck& check : judgement->terms)
            if (check.term == pass.pass.terms.front()) comparison = &check.comparison;
      }
      if (comparison != nullptr || pass.pass.kind == plan::PassKind::full) {
        static const std::vector<float> none;
        const std::vector<float> heat =
            difference_heat_map(pass.reference, pass.submission, comparison ? comparison->excess : none);
        if (auto ok = image("difference", "png", heat); !ok) return std::unexpected(ok.error());
        written.passes.emplace_back(setup.name, pass.pass.name);
      }
      const spec::JudgedTerm* judged =
          pass.pass.kind == plan::PassKind::isolated ? task.judged(pass.pass.terms.front()) : nullptr;
      const std::vector<float>& tolerance =
          pass.tolerance(judged ? judged->tolerance : task.tolerance, /*with_sensitivity=*/true);
      if (auto ok = image("tolerance", "png", tolerance_picture(tolerance)); !ok)
        return std::unexpected(ok.error());
      if (std::find(options.readout.begin(), options.readout.end(), std::pair{setup.name, pass.pass.name}) !=
          options.readout.end()) {
        const Result<std::string> script = pixel_data_script(setup.name, pass, tolerance);
        if (!script) return std::unexpected(script.error());
        if (auto ok = files.text(pixel_data_path(setup.name, pass.pass.name), *script); !ok)
          return std::unexpected(ok.error());
      }
      if (options.exr) {
        std::vector<float> rgb(tolerance.size() * 3);
        for (std::size_t i = 0; i < tolerance.size(); ++i)
          rgb[i * 3] = rgb[i * 3 + 1] = rgb[i * 3 + 2] = tolerance[i];
        if (auto ok = image("tolerance", "exr", rgb); !ok) return std::unexpected(ok.error());
      }
    }
  }
  return written;
}

}  // namespace grader::report
