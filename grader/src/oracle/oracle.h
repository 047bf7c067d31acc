// An independent evaluation of each shipped task's lighting model (docs/tasks.md section 2) on
// the CPU, in double precision, at pixel centres: a small rasterizer plus the formulas. It
// shares no code with the shaders; `grader verify` compares it with the reference render so the
// reference provably means what the contract says.
#pragma once

#include <optional>
#include <string>

#include "core/image.h"
#include "core/uniforms.h"
#include "scene/mesh.h"

namespace grader::oracle {

// True when the oracle knows the task's model (the ten tasks of docs/tasks.md).
bool knows_task(const std::string& task_name);

// Renders `mesh` with the uniform values of one pass (as the engine would receive them).
// Triangles that reach behind the camera are left out; the shipped scenes have none.
std::optional<Image> render(const std::string& task_name, const scene::Mesh& mesh, const UniformSet& uniforms,
                            int width, int height);

}  // namespace grader::oracle
