// The render engine: compiles programs, uploads meshes, draws one pass into an offscreen
// RGBA32F framebuffer and reads it back. It renders; it never judges.
//
// Lifecycle: create() makes a context on the chosen backend; build_program() and
// upload_mesh() return handles; render() draws a mesh with a program and a set of uniform
// values and returns the float image with its coverage. One engine per thread.
#pragma once

#include <expected>
#include <memory>
#include <string>

#include "core/image.h"
#include "core/uniforms.h"
#include "engine/context.h"
#include "grader/problem.h"
#include "scene/mesh.h"

namespace grader::engine {

struct ProgramBuild {
  int id = -1;  // >= 0 when linked
  bool vertex_compiled = false;
  bool fragment_compiled = false;
  bool linked = false;
  std::string vertex_log, fragment_log, link_log;
};

// Where the engine feeds a vertex attribute: to the input of that name, or to a fixed
// location whatever its name. Neither: not fed.
struct AttributeSlot {
  std::string name;
  int location = -1;
};

struct ProgramSource {
  std::string vertex;
  std::string fragment;
  std::string color_output;  // the fragment output to bind to location 0; empty: leave as is
  AttributeSlot position, normal, texcoord, tangent;
};

class Engine {
 public:
  static Result<std::unique_ptr<Engine>> create(Backend backend);
  virtual ~Engine() = default;

  // e.g. "llvmpipe (LLVM 15.0.6, 256 bits) / 4.5 (Core Profile) Mesa 22.3.6 / egl (surfaceless)"
  virtual std::string description() const = 0;
  // Makes the engine's context current on the calling thread: every other call assumes it is
  // (several engines in one process: the one made current last draws). False if it cannot be.
  virtual bool make_current() = 0;
  virtual ProgramBuild build_program(const ProgramSource& source) = 0;
  virtual void release_program(int program) = 0;
  // Feeds each vertex its position (w = 1), its normal (w = 0, as a direction), and where the
  // mesh has them its texture coordinates and tangent (w the handedness).
  virtual int upload_mesh(const scene::Mesh& mesh) = 0;
  // Draws and waits for the result. Uniforms the program does not have are skipped.
  virtual Image render(int program, int mesh, const UniformSet& uniforms, int width, int height) = 0;
};

}  // namespace grader::engine
