#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <mutex>
#include <vector>

#include "engine/context.h"

namespace grader::engine {
namespace {

std::string egl_error(const char* what) {
  char code[32];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(eglGetError()));
  return std::string(what) + " failed (EGL error " + code + ")";
}

// How many contexts of this process each display holds: EGL hands out one display per
// platform and device, and eglTerminate ends every context on it, so a display is terminated
// only with its last context (several sessions in one process share it).
// Never destroyed: a context may outlive static destruction (a test's sessions kept in a static
// are ended after every function-local static made later, this map included).
std::map<EGLDisplay, int>& display_users() {
  static auto* users = new std::map<EGLDisplay, int>;
  return *users;
}
std::mutex& display_mutex() {
  static auto* mutex = new std::mutex;
  return *mutex;
}
void use_display(EGLDisplay display) {
  std::lock_guard lock(display_mutex());
  ++display_users()[display];
}
// Terminates `display` unless another context of this process is on it.
void leave_display(EGLDisplay display) {
  std::lock_guard lock(display_mutex());
  auto it = display_users().find(display);
  if (it != display_users().end() && --it->second > 0) return;
  if (it != display_users().end()) display_users().erase(it);
  eglTerminate(display);
}

class EglContext final : public GlContext {
 public:
  EglContext(EGLDisplay display, EGLContext context, std::string platform)
      : display_(display), context_(context), platform_(std::move(platform)) {}
  ~EglContext() override {
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display_, context_);
    leave_display(display_);
  }
  void* proc(const char* name) override { return reinterpret_cast<void*>(eglGetProcAddress(name)); }
  std::string platform() const override { return platform_; }
  bool make_current() override {
    return eglGetCurrentContext() == context_ ||
           eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) == EGL_TRUE;
  }

 private:
  EGLDisplay display_;
  EGLContext context_;
  std::string platform_;
};

// Initializes `display` and makes a GL 3.3 core context current on it, without a surface.
Result<std::unique_ptr<GlContext>> open_on(EGLDisplay display, const std::string& platform) {
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) return fail(egl_error("eglInitialize"));
  use_display(display);
  auto give_up = [&](const char* what) {
    std::string message = egl_error(what);
    leave_display(display);
    return fail(message);
  };
  if (!eglBindAPI(EGL_OPENGL_API)) return give_up("eglBindAPI(OpenGL)");

  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint config_count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &config_count) || config_count == 0) {
    const char* extensions = eglQueryString(display, EGL_EXTENSIONS);
    if (extensions == nullptr || std::strstr(extensions, "EGL_KHR_no_config_context") == nullptr)
      return give_up("eglChooseConfig");
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) return give_up("eglCreateContext(OpenGL 3.3 core)");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    std::string message = egl_error("eglMakeCurrent(no surface)");
    eglDestroyContext(display, context);
    leave_display(display);
    return fail(message);
  }
  return std::make_unique<EglContext>(display, context, platform);
}

// The EGL device platform, as a GPU offers it: every device in turn, GPUs before Mesa's
// software device, until one gives a context. A device that cannot (a GPU without the GL
// driver, say) does not hide the next one.
Result<std::unique_ptr<GlContext>> open_device() {
  auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto query_string =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (query_devices == nullptr) return fail(std::string("no EGL_EXT_device_enumeration"));
  EGLint count = 0;
  if (!query_devices(0, nullptr, &count) || count == 0) return fail(std::string("EGL lists no devices"));
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
  query_devices(count, devices.data(), &count);
  devices.resize(static_cast<std::size_t>(std::max(count, 0)));
  auto software = [&](EGLDeviceEXT device) {
    const char* extensions = query_string ? query_string(device, EGL_EXTENSIONS) : nullptr;
    return extensions != nullptr && std::strstr(extensions, "EGL_MESA_device_software") != nullptr;
  };
  std::stable_partition(devices.begin(), devices.end(), [&](EGLDeviceEXT d) { return !software(d); });
  std::string errors;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
    Result<std::unique_ptr<GlContext>> opened =
        display == EGL_NO_DISPLAY
            ? Result<std::unique_ptr<GlContext>>(fail(egl_error("eglGetPlatformDisplay(device)")))
            : open_on(display, "egl (device)");
    if (opened) return opened;
    errors += (errors.empty() ? "" : "; ") + std::string("device ") + std::to_string(i) + ": " +
              opened.error().message;
  }
  return fail("no EGL device gave an OpenGL 3.3 core context (" + errors + ")");
}

}  // namespace

Result<std::unique_ptr<GlContext>> create_egl_context(bool device_platform) {
  if (device_platform) return open_device();
  EGLDisplay display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (display == EGL_NO_DISPLAY) return fail(egl_error("eglGetPlatformDisplay(surfaceless)"));
  return open_on(display, "egl (surfaceless)");
}

}  // namespace grader::engine
