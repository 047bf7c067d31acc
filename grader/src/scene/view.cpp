#include "scene/view.h"

#include <cmath>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace grader::scene {

glm::mat4 model_matrix(const spec::Transform& model) {
  glm::mat4 m = glm::translate(glm::mat4(1.0f), model.translate);
  m = glm::rotate(m, glm::radians(model.rotate_degrees.z), glm::vec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(model.rotate_degrees.y), glm::vec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(model.rotate_degrees.x), glm::vec3(1, 0, 0));
  return glm::scale(m, model.scale);
}

glm::mat4 view_matrix(const spec::Camera& camera) {
  return glm::lookAt(camera.eye, camera.target, camera.up);
}

glm::mat4 projection_matrix(const spec::Camera& camera, float aspect) {
  return glm::perspective(glm::radians(camera.fov_degrees), aspect, camera.near_plane, camera.far_plane);
}

glm::mat3 normal_matrix(const glm::mat4& matrix) { return glm::inverseTranspose(glm::mat3(matrix)); }

SceneState scene_state(const spec::Scene& scene, const spec::LightSetup& setup, float aspect,
                       spec::Space space) {
  SceneState state;
  state.space = space;
  state.projection = projection_matrix(scene.camera, aspect);
  state.view = view_matrix(scene.camera);
  state.model = model_matrix(scene.model);
  state.model_view = state.view * state.model;
  const bool in_view = space == spec::Space::view;
  state.normal_matrix = normal_matrix(in_view ? state.model_view : state.model);
  state.camera_position = in_view ? glm::vec3(0.0f) : scene.camera.eye;
  state.material = scene.material;
  for (const spec::Light& light : setup.lights) {
    LightState l;
    l.kind = light.kind;
    l.direction = in_view ? glm::normalize(glm::mat3(state.view) * glm::normalize(light.direction))
                          : glm::normalize(light.direction);
    l.position = in_view ? glm::vec3(state.view * glm::vec4(light.position, 1.0f)) : light.position;
    // A headlight is at the eye, wherever the scene puts the camera.
    if (light.kind == spec::LightKind::headlight) l.position = state.camera_position;
    l.ambient = light.ambient;
    l.diffuse = light.diffuse;
    l.specular = light.specular;
    l.spot_cos_cutoff = std::cos(glm::radians(light.spot_cutoff_degrees));
    l.spot_exponent = light.spot_exponent;
    l.attenuation = light.attenuation;
    state.lights.push_back(l);
  }
  return state;
}

}  // namespace grader::scene
