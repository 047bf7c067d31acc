// The OSMesa backend, with libOSMesa loaded at run time (docs/platform.md section 2): Mesa
// removed OSMesa after 25.0, so the grader must start, and grade with EGL, where it is absent.
// No OSMesa or GL header is included (GL/osmesa.h goes with libosmesa6-dev, and it includes
// GL/gl.h, which clashes with the engine's GL/glcorearb.h): what is used is declared here.
#include <dlfcn.h>

#include <memory>
#include <string>
#include <vector>

#include "engine/context.h"

namespace grader::engine {
namespace {

// From Mesa's include/GL/osmesa.h (and GL/gl.h for GL_RGBA, GL_UNSIGNED_BYTE); these values are
// part of OSMesa's ABI, so they hold for every libOSMesa.so.8.
using OSMesaContext = struct osmesa_context*;
using GLboolean = unsigned char;
using GLenum = unsigned int;
using GLsizei = int;
constexpr int kGlRgba = 0x1908;                   // GL_RGBA, which OSMESA_RGBA is
constexpr GLenum kGlUnsignedByte = 0x1401;        // GL_UNSIGNED_BYTE
constexpr int kOsmesaFormat = 0x22;               // OSMESA_FORMAT
constexpr int kOsmesaDepthBits = 0x30;            // OSMESA_DEPTH_BITS
constexpr int kOsmesaProfile = 0x33;              // OSMESA_PROFILE
constexpr int kOsmesaCoreProfile = 0x34;          // OSMESA_CORE_PROFILE
constexpr int kOsmesaContextMajorVersion = 0x36;  // OSMESA_CONTEXT_MAJOR_VERSION
constexpr int kOsmesaContextMinorVersion = 0x37;  // OSMESA_CONTEXT_MINOR_VERSION
using CreateContextAttribsFn = OSMesaContext (*)(const int* attrib_list, OSMesaContext sharelist);
using MakeCurrentFn = GLboolean (*)(OSMesaContext ctx, void* buffer, GLenum type, GLsizei width, GLsizei height);
using DestroyContextFn = void (*)(OSMesaContext ctx);
using ProcFn = void (*)();
using GetProcAddressFn = ProcFn (*)(const char* name);

// libOSMesa's entry points, or why there are none. Loaded once per process and never unloaded
// (Mesa's libraries do not survive dlclose well).
struct Osmesa {
  CreateContextAttribsFn create = nullptr;
  MakeCurrentFn make_current = nullptr;
  DestroyContextFn destroy = nullptr;
  GetProcAddressFn get_proc = nullptr;
  std::string error;  // empty when loaded
};

const Osmesa& osmesa() {
  static const Osmesa loaded = [] {
    Osmesa o;
    void* handle = nullptr;
    std::string detail;
    for (const char* name : {"libOSMesa.so.8", "libOSMesa.so"}) {
      handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (handle != nullptr) break;
      const char* why = dlerror();
      // The first name's reason is the one worth telling, unless it is only "not found".
      if (why != nullptr && detail.empty()) detail = why;
    }
    if (handle == nullptr) {
      o.error = "the OSMesa backend needs libOSMesa (Debian package libosmesa6), " + std::string(kNotInstalled) +
                "; use --backend egl (the default)";
      if (detail.find("No such file") == std::string::npos && !detail.empty()) o.error += " (" + detail + ")";
      return o;
    }
    o.create = reinterpret_cast<CreateContextAttribsFn>(dlsym(handle, "OSMesaCreateContextAttribs"));
    o.make_current = reinterpret_cast<MakeCurrentFn>(dlsym(handle, "OSMesaMakeCurrent"));
    o.destroy = reinterpret_cast<DestroyContextFn>(dlsym(handle, "OSMesaDestroyContext"));
    o.get_proc = reinterpret_cast<GetProcAddressFn>(dlsym(handle, "OSMesaGetProcAddress"));
    if (!o.create || !o.make_current || !o.destroy || !o.get_proc)
      o.error = "the installed libOSMesa lacks OSMesaCreateContextAttribs, OSMesaMakeCurrent, "
                "OSMesaDestroyContext or OSMesaGetProcAddress (it is too old); "
                "use --backend egl (the default)";
    return o;
  }();
  return loaded;
}

class OsmesaContext final : public GlContext {
 public:
  explicit OsmesaContext(OSMesaContext context) : context_(context) {}
  ~OsmesaContext() override { osmesa().destroy(context_); }
  void* proc(const char* name) override { return reinterpret_cast<void*>(osmesa().get_proc(name)); }
  std::string platform() const override { return "osmesa"; }
  bool make_current() override {
    return osmesa().make_current(context_, buffer.data(), kGlUnsignedByte, 1, 1) != 0;
  }

  // OSMesa needs a colour buffer to make a context current; the engine renders into its own
  // framebuffer object, so a 1x1 buffer is enough.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4, 0);

 private:
  OSMesaContext context_;
};

}  // namespace

Result<std::unique_ptr<GlContext>> create_osmesa_context() {
  const Osmesa& lib = osmesa();
  if (!lib.error.empty()) return fail(lib.error);
  const int attribs[] = {kOsmesaFormat,
                         kGlRgba,
                         kOsmesaDepthBits,
                         0,
                         kOsmesaProfile,
                         kOsmesaCoreProfile,
                         kOsmesaContextMajorVersion,
                         3,
                         kOsmesaContextMinorVersion,
                         3,
                         0};
  OSMesaContext raw = lib.create(attribs, nullptr);
  if (raw == nullptr) return fail(std::string("OSMesaCreateContextAttribs(3.3 core) failed"));
  auto context = std::make_unique<OsmesaContext>(raw);
  if (!lib.make_current(raw, context->buffer.data(), kGlUnsignedByte, 1, 1))
    return fail(std::string("OSMesaMakeCurrent failed"));
  return context;
}

}  // namespace grader::engine
