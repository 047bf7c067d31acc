#include "plan/plan.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/view.h"
#include "spec/contract.h"

namespace grader::plan {

std::vector<spec::Term> lighting_terms(const spec::Task& task) {
  std::vector<spec::Term> terms;
  for (spec::Term term : spec::kLightingTerms)
    if (task.judged(term)) terms.push_back(term);
  return terms;
}

Pass full_pass() {
  Pass pass{PassKind::full, {}, "full"};
  for (spec::Term term : spec::kLightingTerms) pass.terms.push_back(term);
  return pass;
}

Pass isolated_pass(spec::Term term) { return {PassKind::isolated, {term}, spec::term_name(term)}; }

Pass pair_pass(spec::Term first, spec::Term second) {
  return {
      PassKind::pair, {first, second}, std::string(spec::term_name(first)) + "+" + spec::term_name(second)};
}

Pass dark_pass() { return {PassKind::dark, {}, "dark"}; }

Pass close_up_pass() {
  Pass pass = full_pass();
  pass.kind = PassKind::close_up;
  pass.name = "close-up";
  return pass;
}

std::vector<Pass> standard_passes(const spec::Task& task) {
  std::vector<Pass> passes = {full_pass(), dark_pass()};
  for (spec::Term term : lighting_terms(task)) passes.push_back(isolated_pass(term));
  return passes;
}

std::vector<Setup> setups(const spec::Task& task, int width, int height) {
  std::vector<Setup> out;
  const float aspect = static_cast<float>(width) / static_cast<float>(height);
  for (std::size_t s = 0; s < task.scenes.size(); ++s) {
    const spec::Scene& scene = task.scenes[s];
    for (const std::string& light_name : scene.lights) {
      const spec::Light* light = task.light(light_name);
      const auto l = static_cast<std::size_t>(light - task.lights.data());
      out.push_back({s, l, spec::SetupName{scene.name, light_name}, light->kind,
                     scene::scene_uniforms(scene, *light, aspect)});
    }
  }
  return out;
}

UniformSet pass_uniforms(const Setup& setup, const Pass& pass) {
  UniformSet uniforms = setup.uniforms;
  if (pass.kind == PassKind::close_up) {
    // The model-view's turn and shape kept, its size made 0.15 (the meshes span about one
    // unit from their centre) and its centre put 0.6 in front of the camera.
    const glm::mat4 model_view = std::get<glm::mat4>(*find_uniform(uniforms, "uModelViewMatrix"));
    const glm::mat3 linear(model_view);
    const float size = std::max({glm::length(linear[0]), glm::length(linear[1]), glm::length(linear[2])});
    glm::mat4 close_up(linear * (size > 0 ? 0.15f / size : 1.0f));
    close_up[3] = glm::vec4(0.0f, 0.0f, -0.6f, 1.0f);
    set_uniform(uniforms, "uModelViewMatrix", close_up);
    set_uniform(uniforms, "uNormalMatrix", scene::normal_matrix(close_up));
  }
  for (spec::Term term : spec::kLightingTerms) {
    if (std::find(pass.terms.begin(), pass.terms.end(), term) != pass.terms.end()) continue;
    for (const char* name : spec::term_switches(term)) set_uniform(uniforms, name, glm::vec3(0.0f));
  }
  return uniforms;
}

bool scalable(spec::Term term) {
  return std::any_of(std::begin(spec::kContractUniforms), std::end(spec::kContractUniforms),
                     [&](const spec::ContractUniform& u) {
                       return u.role == spec::UniformRole::material && u.term == term;
                     });
}

void scale_term(UniformSet& uniforms, const TermScale& scale) {
  for (const spec::ContractUniform& u : spec::kContractUniforms) {
    if (u.role != spec::UniformRole::material || u.term != scale.term) continue;
    if (const UniformData* d = find_uniform(uniforms, u.name))
      set_uniform(uniforms, u.name, std::get<glm::vec3>(*d) * scale.factor);
  }
}

namespace {

// Two unit axes perpendicular to `v` (any two, when v is zero).
std::pair<glm::vec3, glm::vec3> perpendicular_axes(const glm::vec3& v) {
  const float length = glm::length(v);
  const glm::vec3 n = length > 0 ? v / length : glm::vec3(0, 0, 1);
  const glm::vec3 helper = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 a = glm::normalize(glm::cross(n, helper));
  return {a, glm::cross(n, a)};
}

glm::mat3 rotation(const glm::vec3& axis, float degrees) {
  return glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(degrees), axis));
}

}  // namespace

// Longer than a screen on purpose: the list of perturbations, one short block each (the light,
// the normals, the view, the exponent), read best as one list.
std::vector<UniformSet> perturbations(const Setup& setup, const UniformSet& uniforms, float degrees) {
  std::vector<UniformSet> out;
  if (degrees <= 0) return out;
  auto vec = [&](const char* name) {
    const UniformData* d = find_uniform(uniforms, name);
    return d ? std::get<glm::vec3>(*d) : glm::vec3(0);
  };
  const glm::mat4 model_view = std::get<glm::mat4>(*find_uniform(uniforms, "uModelViewMatrix"));
  const glm::vec3 centre = glm::vec3(model_view[3]);  // the object's origin in view space
  // The light.
  if (setup.light_kind == spec::LightKind::directional) {
    const glm::vec3 direction = vec("uLightDirection");
    const auto [a, b] = perpendicular_axes(direction);
    for (const glm::vec3& axis : {a, b}) {
      UniformSet u = uniforms;
      set_uniform(u, "uLightDirection", rotation(axis, degrees) * direction);
      out.push_back(std::move(u));
    }
  } else {
    // Turn the light's position about the object's centre.
    const glm::vec3 offset = vec("uLightPosition") - centre;
    const auto [a, b] = perpendicular_axes(offset);
    for (const glm::vec3& axis : {a, b}) {
      UniformSet u = uniforms;
      set_uniform(u, "uLightPosition", centre + rotation(axis, degrees) * offset);
      out.push_back(std::move(u));
    }
    if (setup.light_kind == spec::LightKind::spot) {
      UniformSet u = uniforms;
      const float cutoff = std::get<float>(*find_uniform(uniforms, "uSpotCosCutoff"));
      const float angle = std::acos(std::clamp(cutoff, -1.0f, 1.0f));
      set_uniform(u, "uSpotCosCutoff", std::cos(std::min(angle + glm::radians(degrees), glm::pi<float>())));
      out.push_back(std::move(u));
    }
  }
  // The normals: the normal matrix turned about two axes of view space.
  const glm::mat3 normal = std::get<glm::mat3>(*find_uniform(uniforms, "uNormalMatrix"));
  for (const glm::vec3& axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}) {
    UniformSet u = uniforms;
    set_uniform(u, "uNormalMatrix", rotation(axis, degrees) * normal);
    out.push_back(std::move(u));
  }
  // The view: the object turned about its own centre (positions and normals together), so the
  // view vector meets every point at a slightly different angle.
  for (const glm::vec3& axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}) {
    UniformSet u = uniforms;
    const glm::mat4 turn = glm::translate(glm::mat4(1.0f), centre) *
                           glm::rotate(glm::mat4(1.0f), glm::radians(degrees), axis) *
                           glm::translate(glm::mat4(1.0f), -centre);
    set_uniform(u, "uModelViewMatrix", turn * model_view);
    set_uniform(u, "uNormalMatrix", rotation(axis, degrees) * normal);
    out.push_back(std::move(u));
  }
  // The exponent.
  if (const UniformData* shininess = find_uniform(uniforms, "uShininess")) {
    UniformSet u = uniforms;
    set_uniform(u, "uShininess", std::get<float>(*shininess) * (1.0f + degrees / 100.0f));
    out.push_back(std::move(u));
  }
  return out;
}

}  // namespace grader::plan
