// The C interface of the image module (grader_images.so), loaded with dlopen.
#pragma once

#include <cstddef>

extern "C" {
// Writes `channels` floats per pixel, rows from the top, to `path` (format from the
// extension). Returns 0, or non-zero with a message in `error`.
using GraderWriteImageFn = int (*)(const char* path, int width, int height, int channels, const float* data,
                                   char* error, int error_size);

// Receives the bytes of an image encoded into memory, once, whole; `context` is the caller's.
using GraderImageBytesFn = void (*)(void* context, const unsigned char* bytes, std::size_t size);
// Encodes as GraderWriteImageFn would write a file named "image.<extension>", with the same
// encoder and settings (so the same bytes), but into memory: no file is opened. The bytes go to
// `take`, called once on success. Not every format can be written to memory (OpenImageIO's
// supports("ioproxy")); PNG can, from OpenImageIO 2.3 on.
using GraderEncodeImageFn = int (*)(const char* extension, int width, int height, int channels,
                                    const float* data, GraderImageBytesFn take, void* context, char* error,
                                    int error_size);
}

inline constexpr const char* kGraderWriteImageSymbol = "grader_write_image";
inline constexpr const char* kGraderEncodeImageSymbol = "grader_encode_image";
