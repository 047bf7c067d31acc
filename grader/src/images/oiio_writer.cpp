// The image module: the only code that links OpenImageIO.
#include <OpenImageIO/filesystem.h>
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

// Encodes to the file `name` (its extension picks the format) or, with `proxy`, into the proxy
// as the file `name` would be: one encoder, one set of settings, whichever the bytes go to.
// Memory goes through OpenImageIO's IOProxy rather than a memfd named /proc/self/fd/N: the
// format is picked by the name's extension, which such a path lacks, and an IOProxy needs
// neither /proc nor a descriptor. OpenImageIO's PNG writer writes a file through an IOProxy
// too (its own, on the file), so the bytes are the same; 2.4 (Debian 12) and 2.5 (Debian 13)
// both write PNG to one (supports("ioproxy")).
int encode(const std::string& name, OIIO::Filesystem::IOProxy* proxy, int width, int height, int channels,
           const float* data, char* error, int error_size) {
  const bool png = name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0;
  auto out = OIIO::ImageOutput::create(name);
  if (!out) {
    set_error(error, error_size, "no image writer for " + name + ": " + OIIO::geterror());
    return 1;
  }
  if (proxy != nullptr && (!out->supports("ioproxy") || !out->set_ioproxy(proxy))) {
    set_error(error, error_size,
              std::string("OpenImageIO ") + OIIO_VERSION_STRING + " cannot write " + out->format_name() +
                  " into memory");
    return 1;
  }
  OIIO::ImageSpec spec(width, height, channels, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  if (!out->open(name, spec)) {
    set_error(error, error_size, out->geterror());
    return 1;
  }
  const std::size_t count = static_cast<std::size_t>(width) * height * channels;
  std::vector<float> pixels(data, data + count);
  if (png)  // what a viewer sees; NaN shows as black
    for (float& v : pixels) v = v == v ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
  bool ok = out->write_image(OIIO::TypeDesc::FLOAT, pixels.data());
  if (!ok) set_error(error, error_size, out->geterror());
  // The format's last bytes are written here (PNG's end chunk).
  if (!out->close() && ok) {
    set_error(error, error_size, out->geterror());
    ok = false;
  }
  return ok ? 0 : 1;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int grader_write_image(const char* path, int width,
                                                                         int height, int channels,
                                                                         const float* data, char* error,
                                                                         int error_size) {
  return encode(path, nullptr, width, height, channels, data, error, error_size);
}

extern "C" __attribute__((visibility("default"))) int grader_encode_image(
    const char* extension, int width, int height, int channels, const float* data, GraderImageBytesFn take,
    void* context, char* error, int error_size) {
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  const int status =
      encode(std::string("image.") + extension, &proxy, width, height, channels, data, error, error_size);
  if (status == 0) take(context, bytes.data(), bytes.size());
  return status;
}
