// The C interface of the image module (grader_images.so), loaded with dlopen.
#pragma once

extern "C" {
// Writes `channels` floats per pixel, rows from the top, to `path` (format from the
// extension). Returns 0, or non-zero with a message in `error`.
using GraderWriteImageFn = int (*)(const char* path, int width, int height, int channels, const float* data,
                                   char* error, int error_size);
}

inline constexpr const char* kGraderWriteImageSymbol = "grader_write_image";
