#include <algorithm>
#include <cstring>
#include <map>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "core/stage_times.h"
#include "engine/engine.h"
#include "engine/gl_api.h"

namespace grader::engine {
namespace {

// A vertex as uploaded: position (3), normal (4, w = 0), texture coordinates (2), tangent (4).
constexpr std::size_t kVertexFloats = 13;

struct GpuMesh {
  GLuint vertex_buffer = 0;
  GLuint index_buffer = 0;
  GLsizei index_count = 0;
  bool texcoords = false, tangents = false;  // the mesh has them: fed, else left at GL's (0, 0, 0, 1)
};

struct GpuProgram {
  GLuint program = 0;
  GLint position_location = -1;
  GLint normal_location = -1;
  GLint texcoord_location = -1;
  GLint tangent_location = -1;
  struct UniformSlot {
    GLint location = -1;
    GLint type = 0;  // GL_FLOAT_VEC3, GL_FLOAT_VEC4, ...: as the shader declares it
  };
  std::map<std::string, UniformSlot> uniforms;
  bool drawn = false;  // the first draw compiles the program's code (llvmpipe's JIT)
};

class GlEngine final : public Engine {
 public:
  GlEngine(std::unique_ptr<GlContext> context, GlApi gl) : context_(std::move(context)), gl_(gl) {
    gl_.GenVertexArrays(1, &vertex_array_);
    gl_.BindVertexArray(vertex_array_);
    gl_.GenFramebuffers(1, &framebuffer_);
    auto text = [&](GLenum what) {
      const GLubyte* s = gl_.GetString(what);
      return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    description_ = text(GL_RENDERER) + " / " + text(GL_VERSION) + " / " + context_->platform();
  }

  ~GlEngine() override {
    context_->make_current();  // its objects, not those of whichever context is current
    for (auto& [id, program] : programs_) gl_.DeleteProgram(program.program);
    for (GpuMesh& mesh : meshes_) {
      gl_.DeleteBuffers(1, &mesh.vertex_buffer);
      gl_.DeleteBuffers(1, &mesh.index_buffer);
    }
    release_targets();
    gl_.DeleteFramebuffers(1, &framebuffer_);
    gl_.DeleteVertexArrays(1, &vertex_array_);
  }

  std::string description() const override { return description_; }
  bool make_current() override { return context_->make_current(); }

  ProgramBuild build_program(const ProgramSource& source) override {
    ProgramBuild build;
    GLuint vs = compile(GL_VERTEX_SHADER, source.vertex, build.vertex_compiled, build.vertex_log);
    GLuint fs = compile(GL_FRAGMENT_SHADER, source.fragment, build.fragment_compiled, build.fragment_log);
    if (!build.vertex_compiled || !build.fragment_compiled) {
      gl_.DeleteShader(vs);
      gl_.DeleteShader(fs);
      return build;
    }
    GLuint program = gl_.CreateProgram();
    gl_.AttachShader(program, vs);
    gl_.AttachShader(program, fs);
    // A named attribute is bound to the first location that no fixed one takes.
    const AttributeSlot* slots[] = {&source.position, &source.normal, &source.texcoord, &source.tangent};
    const auto fixed = [&](int location) {
      return std::any_of(std::begin(slots), std::end(slots), [&](const AttributeSlot* s) { return s->location == location; });
    };
    int next_free = 0;
    for (const AttributeSlot* slot : slots) {
      if (slot->name.empty()) continue;
      while (fixed(next_free)) ++next_free;
      gl_.BindAttribLocation(program, static_cast<GLuint>(next_free++), slot->name.c_str());
    }
    if (!source.color_output.empty()) gl_.BindFragDataLocation(program, 0, source.color_output.c_str());
    gl_.LinkProgram(program);
    gl_.DeleteShader(vs);
    gl_.DeleteShader(fs);
    GLint linked = GL_FALSE;
    gl_.GetProgramiv(program, GL_LINK_STATUS, &linked);
    build.link_log = program_log(program);
    if (linked != GL_TRUE) {
      gl_.DeleteProgram(program);
      return build;
    }
    build.linked = true;
    GpuProgram entry;
    entry.program = program;
    auto location = [&](const AttributeSlot& slot) -> GLint {
      if (slot.location >= 0) return slot.location;
      return slot.name.empty() ? -1 : gl_.GetAttribLocation(program, slot.name.c_str());
    };
    entry.position_location = location(source.position);
    entry.normal_location = location(source.normal);
    entry.texcoord_location = location(source.texcoord);
    entry.tangent_location = location(source.tangent);
    build.id = next_program_++;
    programs_.emplace(build.id, std::move(entry));
    return build;
  }

  void release_program(int program) override {
    auto it = programs_.find(program);
    if (it == programs_.end()) return;
    gl_.DeleteProgram(it->second.program);
    programs_.erase(it);
  }

  int upload_mesh(const scene::Mesh& mesh) override {
    std::vector<float> interleaved;
    interleaved.reserve(mesh.positions.size() * kVertexFloats);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      const glm::vec3& p = mesh.positions[i];
      const glm::vec3 n = i < mesh.normals.size() ? mesh.normals[i] : glm::vec3(0, 0, 1);
      const glm::vec2 t = i < mesh.texcoords.size() ? mesh.texcoords[i] : glm::vec2(0);
      const glm::vec4 g = i < mesh.tangents.size() ? mesh.tangents[i] : glm::vec4(1, 0, 0, 1);
      interleaved.insert(interleaved.end(), {p.x, p.y, p.z, n.x, n.y, n.z, 0.0f, t.x, t.y, g.x, g.y, g.z, g.w});
    }
    GpuMesh gpu;
    gpu.texcoords = !mesh.texcoords.empty();
    gpu.tangents = !mesh.tangents.empty();
    gl_.GenBuffers(1, &gpu.vertex_buffer);
    gl_.BindBuffer(GL_ARRAY_BUFFER, gpu.vertex_buffer);
    gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)),
                   interleaved.data(), GL_STATIC_DRAW);
    gl_.GenBuffers(1, &gpu.index_buffer);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, gpu.index_buffer);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)), mesh.indices.data(),
                   GL_STATIC_DRAW);
    gpu.index_count = static_cast<GLsizei>(mesh.indices.size());
    meshes_.push_back(gpu);
    return static_cast<int>(meshes_.size() - 1);
  }

  Image render(int program_id, int mesh_id, const UniformSet& uniforms, int width, int height) override {
    Image image(width, height);
    auto found = programs_.find(program_id);
    if (found == programs_.end() || mesh_id < 0 || mesh_id >= static_cast<int>(meshes_.size())) return image;
    GpuProgram& program = found->second;
    const GpuMesh& mesh = meshes_[static_cast<std::size_t>(mesh_id)];
    // For `grader bench`: the first draw of a program (the JIT) apart from the others.
    StageTimes* times = active_stage_times();
    if (times) ++(program.drawn ? times->renders : times->first_renders);
    StageTimer draw_timer(program.drawn ? &StageTimes::draws : &StageTimes::first_draw);
    program.drawn = true;
    ensure_targets(width, height);

    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_.Viewport(0, 0, width, height);
    gl_.Enable(GL_DEPTH_TEST);
    gl_.DepthFunc(GL_LESS);
    gl_.Disable(GL_CULL_FACE);
    gl_.ClearColor(0, 0, 0, 0);
    gl_.ClearDepth(1.0);
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    gl_.UseProgram(program.program);
    for (const UniformValue& uniform : uniforms) set_uniform(program, uniform);

    gl_.BindVertexArray(vertex_array_);
    gl_.BindBuffer(GL_ARRAY_BUFFER, mesh.vertex_buffer);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.index_buffer);
    const GLsizei stride = kVertexFloats * sizeof(float);
    for (GLuint location = 0; location < 16; ++location) gl_.DisableVertexAttribArray(location);
    bind_attribute(program.position_location, 3, stride, 0);
    bind_attribute(program.normal_location, 4, stride, 3 * sizeof(float));
    if (mesh.texcoords) bind_attribute(program.texcoord_location, 2, stride, 7 * sizeof(float));
    if (mesh.tangents) bind_attribute(program.tangent_location, 4, stride, 9 * sizeof(float));
    gl_.DrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
    gl_.Finish();
    draw_timer.stop();
    StageTimer readback_timer(&StageTimes::readback);

    // Read back, flipping rows so that row 0 is the top of the picture.
    std::vector<float> colour(static_cast<std::size_t>(width) * height * 4);
    std::vector<float> depth(static_cast<std::size_t>(width) * height);
    gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl_.ReadBuffer(GL_COLOR_ATTACHMENT0);
    gl_.ReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, colour.data());
    gl_.ReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    for (int y = 0; y < height; ++y) {
      const int source_row = height - 1 - y;
      std::memcpy(&image.rgba[image.index(0, y) * 4],
                  &colour[static_cast<std::size_t>(source_row) * width * 4],
                  sizeof(float) * 4 * static_cast<std::size_t>(width));
      for (int x = 0; x < width; ++x)
        image.covered[image.index(x, y)] =
            depth[static_cast<std::size_t>(source_row) * width + x] < 1.0f ? 1 : 0;
    }
    gl_.UseProgram(0);
    while (gl_.GetError() != GL_NO_ERROR) {
    }
    return image;
  }

 private:
  GLuint compile(GLenum stage, const std::string& text, bool& ok, std::string& log) {
    GLuint shader = gl_.CreateShader(stage);
    const char* source = text.c_str();
    const GLint length = static_cast<GLint>(text.size());
    gl_.ShaderSource(shader, 1, &source, &length);
    gl_.CompileShader(shader);
    GLint status = GL_FALSE;
    gl_.GetShaderiv(shader, GL_COMPILE_STATUS, &status);
    ok = status == GL_TRUE;
    GLint size = 0;
    gl_.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &size);
    std::string text_log(static_cast<std::size_t>(std::max(size, 0)), '\0');
    if (size > 0) gl_.GetShaderInfoLog(shader, size, nullptr, text_log.data());
    log = text_log.c_str();
    return shader;
  }

  std::string program_log(GLuint program) {
    GLint size = 0;
    gl_.GetProgramiv(program, GL_INFO_LOG_LENGTH, &size);
    std::string log(static_cast<std::size_t>(std::max(size, 0)), '\0');
    if (size > 0) gl_.GetProgramInfoLog(program, size, nullptr, log.data());
    return log.c_str();
  }

  void bind_attribute(GLint location, GLint components, GLsizei stride, std::size_t offset) {
    if (location < 0) return;
    const auto index = static_cast<GLuint>(location);
    gl_.EnableVertexAttribArray(index);
    gl_.VertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<const void*>(offset));
  }

  void set_uniform(GpuProgram& program, const UniformValue& uniform) {
    auto cached = program.uniforms.find(uniform.name);
    if (cached == program.uniforms.end()) {
      GpuProgram::UniformSlot slot;
      slot.location = gl_.GetUniformLocation(program.program, uniform.name.c_str());
      const char* name = uniform.name.c_str();
      GLuint index = GL_INVALID_INDEX;
      gl_.GetUniformIndices(program.program, 1, &name, &index);
      if (index != GL_INVALID_INDEX) gl_.GetActiveUniformsiv(program.program, 1, &index, GL_UNIFORM_TYPE, &slot.type);
      cached = program.uniforms.emplace(uniform.name, slot).first;
    }
    const GLint location = cached->second.location;
    if (location < 0) return;
    const GLint declared = cached->second.type;
    std::visit(
        [&](const auto& value) {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, float>)
            gl_.Uniform1f(location, value);
          else if constexpr (std::is_same_v<T, int>)
            gl_.Uniform1i(location, value);  // an int or a bool
          else if constexpr (std::is_same_v<T, glm::vec3>) {
            // A colour declared as a vec4 (a framework's `uniform vec4 uColor`): opaque.
            // A scalar strength (`uniform float uAmbientStrength`): the first channel (the task
            // gives grey values for it, spec::check_grey).
            if (declared == GL_FLOAT_VEC4) gl_.Uniform4f(location, value.x, value.y, value.z, 1.0f);
            else if (declared == GL_FLOAT) gl_.Uniform1f(location, value.x);
            else gl_.Uniform3fv(location, 1, glm::value_ptr(value));
          }
          else if constexpr (std::is_same_v<T, glm::vec4>) {
            // A light position with its w: whole into a vec4; into a vec3, a point's position,
            // and 0 for a directional light (w = 0), which a vec3 position cannot carry.
            const glm::vec3 position = value.w != 0.0f ? glm::vec3(value) : glm::vec3(0.0f);
            if (declared == GL_FLOAT_VEC4) gl_.Uniform4f(location, value.x, value.y, value.z, value.w);
            else gl_.Uniform3fv(location, 1, glm::value_ptr(position));
          }
          else if constexpr (std::is_same_v<T, glm::mat3>) {
            // A normal matrix declared as a mat4 (u_worldInverseTranspose): the 3x3 in its corner.
            if (declared == GL_FLOAT_MAT4) gl_.UniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(glm::mat4(value)));
            else gl_.UniformMatrix3fv(location, 1, GL_FALSE, glm::value_ptr(value));
          }
          else
            gl_.UniformMatrix4fv(location, 1, GL_FALSE, glm::value_ptr(value));
        },
        uniform.value);
  }

  void ensure_targets(int width, int height) {
    if (width == target_width_ && height == target_height_) return;
    release_targets();
    gl_.GenTextures(1, &colour_texture_);
    gl_.BindTexture(GL_TEXTURE_2D, colour_texture_);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, width, height, 0, GL_RGBA, GL_FLOAT, nullptr);
    gl_.GenRenderbuffers(1, &depth_buffer_);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, depth_buffer_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, width, height);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_.FramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, colour_texture_, 0);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_buffer_);
    const GLenum draw_buffer = GL_COLOR_ATTACHMENT0;
    gl_.DrawBuffers(1, &draw_buffer);
    target_width_ = width;
    target_height_ = height;
  }

  void release_targets() {
    if (colour_texture_ != 0) gl_.DeleteTextures(1, &colour_texture_);
    if (depth_buffer_ != 0) gl_.DeleteRenderbuffers(1, &depth_buffer_);
    colour_texture_ = 0;
    depth_buffer_ = 0;
    target_width_ = target_height_ = 0;
  }

  std::unique_ptr<GlContext> context_;
  GlApi gl_;
  std::string description_;
  GLuint vertex_array_ = 0;
  GLuint framebuffer_ = 0;
  GLuint colour_texture_ = 0;
  GLuint depth_buffer_ = 0;
  int target_width_ = 0;
  int target_height_ = 0;
  int next_program_ = 0;
  std::map<int, GpuProgram> programs_;
  std::vector<GpuMesh> meshes_;
};

void* load_from_context(const char* name, void* user) { return static_cast<GlContext*>(user)->proc(name); }

}  // namespace

Result<std::unique_ptr<Engine>> Engine::create(Backend backend) {
  auto context = create_context(backend);
  if (!context) return std::unexpected(context.error());
  GlApi gl;
  if (const char* missing = gl.load(&load_from_context, context->get()))
    return fail(std::string("the GL driver lacks ") + missing);
  GLint major = 0, minor = 0;
  gl.GetIntegerv(GL_MAJOR_VERSION, &major);
  gl.GetIntegerv(GL_MINOR_VERSION, &minor);
  if (major * 10 + minor < 33)
    return fail("the GL context is version " + std::to_string(major) + "." + std::to_string(minor) +
                ", 3.3 core is needed");
  return std::make_unique<GlEngine>(std::move(*context), gl);
}

const char* backend_name(Backend backend) {
  switch (backend) {
    case Backend::egl:
      return "egl";
    case Backend::egl_device:
      return "egl-device";
    case Backend::osmesa:
      return "osmesa";
  }
  return "?";
}

Result<Backend> parse_backend(const std::string& name) {
  if (name == "egl") return Backend::egl;
  if (name == "egl-device") return Backend::egl_device;
  if (name == "osmesa") return Backend::osmesa;
  return fail("unknown backend '" + name + "' (choose egl, egl-device or osmesa)");
}

}  // namespace grader::engine
