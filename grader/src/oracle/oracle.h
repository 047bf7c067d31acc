// An independent evaluation of a task's declared lighting model ([model] of the task file,
// docs/tasks.md section 2) on the CPU, in double precision, at pixel centres: a small rasterizer
// plus the formulas. It shares no code with the shaders; `grader verify` compares it with the
// reference render so the reference provably means what the task declares.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "core/image.h"
#include "scene/mesh.h"
#include "scene/view.h"
#include "spec/task.h"

namespace grader::oracle {

// Renders `mesh` with the values of one pass (plan::pass_state) under the task's model: the
// sum of its judged lighting terms over every light (or the headlight). Triangles that reach
// behind the camera are left out; the shipped scenes have none.
Image render(const spec::Task& task, const scene::Mesh& mesh, const scene::SceneState& state, int width,
             int height);

// The object's surface at each pixel centre under `state`, as render() finds it: the point and
// its unit normal in the lighting space (the face's, turned toward the camera, for face shading;
// the vertices' interpolated otherwise), and whether the object covers the pixel.
struct Surface {
  std::vector<glm::vec3> position, normal;
  std::vector<std::uint8_t> covered;
};
Surface surface(const spec::Task& task, const scene::Mesh& mesh, const scene::SceneState& state, int width,
                int height);

}  // namespace grader::oracle
