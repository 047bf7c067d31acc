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

glm::mat3 normal_matrix(const glm::mat4& model_view) { return glm::inverseTranspose(glm::mat3(model_view)); }

UniformSet scene_uniforms(const spec::Scene& scene, const spec::Light& light, float aspect) {
  const glm::mat4 view = view_matrix(scene.camera);
  const glm::mat4 model_view = view * model_matrix(scene.model);
  const spec::Material& m = scene.material;
  const glm::vec3 direction = glm::normalize(glm::mat3(view) * glm::normalize(light.direction));
  const glm::vec3 position = glm::vec3(view * glm::vec4(light.position, 1.0f));
  return {
      {"uProjectionMatrix", projection_matrix(scene.camera, aspect)},
      {"uModelViewMatrix", model_view},
      {"uNormalMatrix", normal_matrix(model_view)},
      {"uKa", m.ka},
      {"uKd", m.kd},
      {"uKs", m.ks},
      {"uKe", m.ke},
      {"uShininess", m.shininess},
      {"uLightAmbient", light.ambient},
      {"uLightDiffuse", light.diffuse},
      {"uLightSpecular", light.specular},
      {"uLightPosition", position},
      {"uLightDirection", direction},
      {"uSpotCosCutoff", std::cos(glm::radians(light.spot_cutoff_degrees))},
      {"uSpotExponent", light.spot_exponent},
  };
}

}  // namespace grader::scene
