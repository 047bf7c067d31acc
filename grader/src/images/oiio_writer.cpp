// The image module: the only code that links OpenImageIO.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "images/image_module.h"

namespace {

void set_error(char* error, int size, const std::string& message) {
  if (size <= 0) return;
  std::strncpy(error, message.c_str(), static_cast<std::size_t>(size - 1));
  error[size - 1] = '\0';
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int grader_write_image(const char* path, int width,
                                                                         int height, int channels,
                                                                         const float* data, char* error,
                                                                         int error_size) {
  const std::string file(path);
  const bool png = file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0;
  auto out = OIIO::ImageOutput::create(file);
  if (!out) {
    set_error(error, error_size, "no image writer for " + file + ": " + OIIO::geterror());
    return 1;
  }
  OIIO::ImageSpec spec(width, height, channels, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (!out->open(file, spec)) {
    set_error(error, error_size, out->geterror());
    return 1;
  }
  const std::size_t count = static_cast<std::size_t>(width) * height * channels;
  std::vector<float> pixels(data, data + count);
  if (png)  // what a viewer sees; NaN shows as black
    for (float& v : pixels) v = v == v ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
  const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, pixels.data());
  if (!ok) set_error(error, error_size, out->geterror());
  out->close();
  return ok ? 0 : 1;
}
