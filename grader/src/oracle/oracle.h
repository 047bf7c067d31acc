// An independent evaluation of a task's declared lighting model ([model] of the task file,
// docs/tasks.md section 2) on the CPU, in double precision, at pixel centres: a small rasterizer
// plus the formulas. It shares no code with the shaders; `grader verify` compares it with the
// reference render so the reference provably means what the task declares.
#pragma once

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

}  // namespace grader::oracle
