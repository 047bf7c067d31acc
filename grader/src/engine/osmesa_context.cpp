// Kept apart from every other GL header: osmesa.h includes gl.h (docs/platform.md section 2).
#include <GL/osmesa.h>

#include <memory>
#include <vector>

#include "engine/context.h"

namespace grader::engine {
namespace {

class OsmesaContext final : public GlContext {
 public:
  explicit OsmesaContext(OSMesaContext context) : context_(context) {}
  ~OsmesaContext() override { OSMesaDestroyContext(context_); }
  void* proc(const char* name) override { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }
  std::string platform() const override { return "osmesa"; }

  // OSMesa needs a colour buffer to make a context current; the engine renders into its own
  // framebuffer object, so a 1x1 buffer is enough.
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4, 0);

 private:
  OSMesaContext context_;
};

}  // namespace

Result<std::unique_ptr<GlContext>> create_osmesa_context() {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext raw = OSMesaCreateContextAttribs(attribs, nullptr);
  if (raw == nullptr) return fail(std::string("OSMesaCreateContextAttribs(3.3 core) failed"));
  auto context = std::make_unique<OsmesaContext>(raw);
  if (!OSMesaMakeCurrent(raw, context->buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
    return fail(std::string("OSMesaMakeCurrent failed"));
  return context;
}

}  // namespace grader::engine
