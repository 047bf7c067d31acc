// From the task's world-space description to the values a render sets, in the space the
// shaders light in: model, view, projection and normal matrices, the camera's position, the
// material, and every light of the setup.
#pragma once

#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>

#include "spec/task.h"

namespace grader::scene {

glm::mat4 model_matrix(const spec::Transform& model);
glm::mat4 view_matrix(const spec::Camera& camera);
glm::mat4 projection_matrix(const spec::Camera& camera, float aspect);
// Inverse transpose of the upper-left 3x3 of a matrix (the model-view or the model matrix).
glm::mat3 normal_matrix(const glm::mat4& matrix);

// One light, in the lighting space.
struct LightState {
  spec::LightKind kind = spec::LightKind::directional;
  glm::vec3 position{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // unit; the way it travels (a spot: its axis)
  glm::vec3 ambient{0.0f}, diffuse{0.0f}, specular{0.0f};
  float spot_cos_cutoff = 1.0f;
  float spot_exponent = 0.0f;
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};
};

// Every value one render sets, before the task's GLSL names are put on them (plan::bind).
// Positions, directions and normals are in the lighting space (spec::Interface::space): in
// view space the camera is at the origin; in world space at `camera_position`.
struct SceneState {
  spec::Space space = spec::Space::view;
  glm::mat4 projection{1.0f}, view{1.0f}, model{1.0f};
  glm::mat4 model_view{1.0f};     // view * model
  glm::mat3 normal_matrix{1.0f};  // object-space normals to the lighting space
  glm::vec3 camera_position{0.0f};
  spec::Material material;
  std::vector<LightState> lights;
};

// One scene lit by one light setup, in `space`.
SceneState scene_state(const spec::Scene& scene, const spec::LightSetup& setup, float aspect,
                       spec::Space space);

}  // namespace grader::scene
