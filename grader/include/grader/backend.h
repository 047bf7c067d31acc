// The rendering backends the grader can draw with (engine/ implements them).
#pragma once

#include <expected>
#include <string>

#include "grader/problem.h"

namespace grader::engine {

enum class Backend {
  egl,         // EGL, Mesa's surfaceless platform; falls back to the device platform
  egl_device,  // EGL_EXT_platform_device: the first device (a GPU where there is one)
  osmesa,      // Mesa's off-screen library
};

// "egl", "egl-device", "osmesa"
const char* backend_name(Backend backend);
Result<Backend> parse_backend(const std::string& name);

}  // namespace grader::engine
