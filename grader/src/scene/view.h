// From the task's world-space description to the view-space values the shaders receive:
// model, view, projection and normal matrices, and lights in view space.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "core/uniforms.h"
#include "spec/task.h"

namespace grader::scene {

glm::mat4 model_matrix(const spec::Transform& model);
glm::mat4 view_matrix(const spec::Camera& camera);
glm::mat4 projection_matrix(const spec::Camera& camera, float aspect);
// Inverse transpose of the upper-left 3x3 of the model-view matrix.
glm::mat3 normal_matrix(const glm::mat4& model_view);

// Every uniform of docs/interface.md section 3 for one scene lit by one light setup.
UniformSet scene_uniforms(const spec::Scene& scene, const spec::Light& light, float aspect);

}  // namespace grader::scene
