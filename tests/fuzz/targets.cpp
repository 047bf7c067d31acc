#include "targets.h"

#include <string>

#include "frontend/frontend.h"
#include "frontend/glsl_syntax.h"
#include "scene/mesh.h"
#include "spec/task.h"

namespace grader::fuzz {

namespace {

std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// A vertex shader of the course's interface, for inputs that are only a fragment shader.
const char* const kVertex =
    "#version 330 core\n"
    "in vec3 aPosition;\n"
    "in vec3 aNormal;\n"
    "uniform mat4 uProjectionMatrix;\n"
    "uniform mat4 uModelViewMatrix;\n"
    "uniform mat3 uNormalMatrix;\n"
    "out vec3 vNormal;\n"
    "out vec3 vPosition;\n"
    "void main() {\n"
    "  vec4 p = uModelViewMatrix * vec4(aPosition, 1.0);\n"
    "  vPosition = p.xyz;\n"
    "  vNormal = uNormalMatrix * aNormal;\n"
    "  gl_Position = uProjectionMatrix * p;\n"
    "}\n";

}  // namespace

void task_file(const std::uint8_t* data, std::size_t size) {
  // As if beside the shipped tasks, so that a task file's "../../reference/<task>" exists and
  // the reader goes on to the terms, lights and scenes after it.
  [[maybe_unused]] auto task =
      spec::parse_task(text_of(data, size), GRADER_SOURCE_DIR "/tasks/fuzz/task.toml");
}

void obj(const std::uint8_t* data, std::size_t size) {
  [[maybe_unused]] auto mesh = scene::parse_obj(text_of(data, size), "fuzz.obj");
}

void frontend(const std::uint8_t* data, std::size_t size) {
  const std::string text = text_of(data, size);
  const auto nul = text.find('\0');
  const frontend::ShaderFile vertex{"fuzz_vert.glsl",
                                    nul == std::string::npos ? kVertex : text.substr(0, nul)};
  const frontend::ShaderFile fragment{"fuzz_frag.glsl",
                                      nul == std::string::npos ? text : text.substr(nul + 1)};
  [[maybe_unused]] auto analysis = frontend::analyze(vertex, fragment);
  // The grader's own GLSL reader, on any text (it is given only what glslang compiled, but
  // must never crash or recurse without bound whatever it is given).
  [[maybe_unused]] auto syntax = frontend::glsl::Syntax::read(fragment.text, true);
  [[maybe_unused]] auto log = frontend::parse_driver_log(text, "fragment", fragment.name);
}

}  // namespace grader::fuzz
