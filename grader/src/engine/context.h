// Offscreen GL contexts: the only backend-specific part of the engine. Each backend creates a
// current OpenGL 3.3 core context with no window and hands out GL entry points.
#pragma once

#include <expected>
#include <memory>
#include <string>
#include <string_view>

#include "grader/backend.h"

namespace grader::engine {

class GlContext {
 public:
  virtual ~GlContext() = default;
  // The address of a GL function, or nullptr.
  virtual void* proc(const char* name) = 0;
  // Which platform was used, e.g. "egl (surfaceless)".
  virtual std::string platform() const = 0;
  // Makes it the current context of the calling thread again: a process with several contexts
  // (a `serve` worker, a session per task) draws into whichever was made current last, not the
  // newest. False when it cannot be.
  virtual bool make_current() = 0;
};

// What a backend whose library is absent says (OSMesa, gone from Mesa after 25.0), and how its
// readers tell: no memory limit explains it (session/isolate), and a benchmark skips that
// backend (bench/sweep). The message may reach them as text from a child process.
inline constexpr std::string_view kNotInstalled = "which is not installed here";
inline bool says_not_installed(const std::string& message) {
  return message.find(kNotInstalled) != std::string::npos;
}

Result<std::unique_ptr<GlContext>> create_egl_context(bool device_platform);
Result<std::unique_ptr<GlContext>> create_osmesa_context();

inline Result<std::unique_ptr<GlContext>> create_context(Backend backend) {
  switch (backend) {
    case Backend::egl: {
      auto surfaceless = create_egl_context(false);
      if (surfaceless) return surfaceless;
      auto device = create_egl_context(true);
      if (device) return device;
      return fail(surfaceless.error().message + "; " + device.error().message);
    }
    case Backend::egl_device:
      return create_egl_context(true);
    case Backend::osmesa:
      return create_osmesa_context();
  }
  return fail(std::string("unknown backend"));
}

}  // namespace grader::engine
