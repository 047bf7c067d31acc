#include "plan/plan.h"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scene/view.h"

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

std::optional<Pass> base_pass(const spec::Task& task, const Pass& pass) {
  if (pass.kind != PassKind::isolated && pass.kind != PassKind::pair) return std::nullopt;
  const std::optional<spec::Term> unswitched = spec::unswitched_term(task);
  if (!unswitched || std::find(pass.terms.begin(), pass.terms.end(), *unswitched) != pass.terms.end())
    return std::nullopt;
  return isolated_pass(*unswitched);
}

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
      const spec::LightSetup* light = task.light(light_name);
      const auto l = static_cast<std::size_t>(light - task.lights.data());
      out.push_back({s, l, spec::SetupName{scene.name, light_name},
                     scene::scene_state(scene, *light, aspect, task.interface.space),
                     spec::scene_resolution(task, scene, width),
                     spec::scene_resolution(task, scene, height)});
    }
  }
  return out;
}

namespace {

using spec::Role;

// The material coefficient of a lighting term.
glm::vec3& coefficient(spec::Material& m, spec::Term term) {
  switch (term) {
    case spec::Term::ambient:
      return m.ka;
    case spec::Term::diffuse:
      return m.kd;
    case spec::Term::specular:
      return m.ks;
    default:
      return m.ke;
  }
}


// Switches a term off: its coefficient and, with a light intensity per term, its intensity on
// every light.
void switch_off(scene::SceneState& state, spec::Term term, bool shared_colour) {
  coefficient(state.material, term) = glm::vec3(0.0f);
  if (shared_colour) return;
  for (scene::LightState& light : state.lights) {
    if (term == spec::Term::ambient) light.ambient = glm::vec3(0.0f);
    if (term == spec::Term::diffuse) light.diffuse = glm::vec3(0.0f);
    if (term == spec::Term::specular) light.specular = glm::vec3(0.0f);
  }
}

// The close-up of plan::close_up_pass: the model-view's turn and shape kept, its size made 0.15
// (the meshes span about one unit from their centre) and its centre put 0.6 in front of the
// camera.
void move_close_up(scene::SceneState& state) {
  const glm::mat3 linear(state.model_view);
  const float size = std::max({glm::length(linear[0]), glm::length(linear[1]), glm::length(linear[2])});
  glm::mat4 close_up(linear * (size > 0 ? 0.15f / size : 1.0f));
  close_up[3] = glm::vec4(0.0f, 0.0f, -0.6f, 1.0f);
  state.model_view = close_up;
  state.model = glm::inverse(state.view) * close_up;
  state.normal_matrix =
      scene::normal_matrix(state.space == spec::Space::view ? state.model_view : state.model);
}

}  // namespace

bool scalable(const spec::Task& task, spec::Term term) {
  const std::optional<Role> role = spec::coefficient_role(term);
  return role && task.interface.find(*role) != nullptr;
}

scene::SceneState pass_state(const spec::Task& task, const Setup& setup, const Pass& pass,
                             const std::optional<TermScale>& scale) {
  scene::SceneState state = setup.state;
  if (pass.kind == PassKind::close_up) move_close_up(state);
  // A term no uniform switches off stays in every render but the dark one, where the object's
  // and the lights' colours go dark instead.
  const std::optional<spec::Term> unswitched = spec::unswitched_term(task);
  for (spec::Term term : spec::kLightingTerms)
    if (std::find(pass.terms.begin(), pass.terms.end(), term) == pass.terms.end() && term != unswitched)
      switch_off(state, term, task.interface.shared_light_colour());
  if (pass.kind == PassKind::dark && unswitched) {
    state.material.colour = glm::vec3(0.0f);
    for (scene::LightState& light : state.lights) light.ambient = light.diffuse = light.specular = glm::vec3(0.0f);
  }
  if (scale && scale->term != spec::Term::geometry) coefficient(state.material, scale->term) *= scale->factor;
  return state;
}

UniformSet bind(const spec::Interface& interface, const scene::SceneState& state) {
  UniformSet out;
  out.reserve(interface.uniforms.size());
  const scene::LightState dark{};  // a slot the setup leaves empty: no intensity
  for (const spec::UniformBinding& b : interface.uniforms) {
    const scene::LightState& light = b.light < static_cast<int>(state.lights.size())
                                         ? state.lights[static_cast<std::size_t>(b.light)]
                                         : dark;
    const spec::Material& m = state.material;
    UniformData value = 0.0f;
    switch (b.role) {
      case Role::projection:
        value = state.projection;
        break;
      case Role::view:
        value = state.view;
        break;
      case Role::model:
        value = state.model;
        break;
      case Role::model_view:
        value = state.model_view;
        break;
      case Role::normal_matrix:
        value = state.normal_matrix;
        break;
      case Role::camera_position:
        value = state.camera_position;
        break;
      case Role::ka:
        value = m.ka;
        break;
      case Role::kd:
        value = m.kd;
        break;
      case Role::ks:
        value = m.ks;
        break;
      case Role::ke:
        value = m.ke;
        break;
      case Role::shininess:
        value = m.shininess;
        break;
      case Role::object_colour:
        value = m.colour;
        break;
      case Role::light_ambient:
        value = light.ambient;
        break;
      case Role::light_diffuse:
        value = light.diffuse;
        break;
      case Role::light_specular:
        value = light.specular;
        break;
      case Role::light_colour:
        value = light.diffuse;
        break;
      case Role::light_position:
        value = light.position;
        break;
      case Role::light_direction:
        value = light.direction;
        break;
      case Role::spot_direction:
        value = light.direction;
        break;
      case Role::spot_cos_cutoff:
        value = light.spot_cos_cutoff;
        break;
      case Role::spot_cutoff_degrees:
        value = glm::degrees(std::acos(std::clamp(light.spot_cos_cutoff, -1.0f, 1.0f)));
        break;
      case Role::spot_exponent:
        value = light.spot_exponent;
        break;
      case Role::attenuation_constant:
        value = light.attenuation.x;
        break;
      case Role::attenuation_linear:
        value = light.attenuation.y;
        break;
      case Role::attenuation_quadratic:
        value = light.attenuation.z;
        break;
    }
    out.push_back({b.name, value});
  }
  for (const spec::FixedUniform& f : interface.fixed)
    std::visit(
        [&](const auto& v) {
          using T = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>)
            out.push_back({f.name, UniformData(v ? 1 : 0)});  // a bool is set as an int
          else
            out.push_back({f.name, UniformData(v)});
        },
        f.value);
  return out;
}

UniformSet pass_uniforms(const spec::Task& task, const Setup& setup, const Pass& pass,
                         const std::optional<TermScale>& scale) {
  return bind(task.interface, pass_state(task, setup, pass, scale));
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

// Longer than a screen on purpose: the list of perturbations, one short block each (the lights,
// the normals, the view, the exponent), read best as one list.
std::vector<scene::SceneState> perturbations(const spec::Task& task, const scene::SceneState& state,
                                             float degrees) {
  std::vector<scene::SceneState> out;
  if (degrees <= 0) return out;
  const bool in_view = state.space == spec::Space::view;
  // The object's origin in the lighting space.
  const glm::vec3 centre = glm::vec3(in_view ? state.model_view[3] : state.model[3]);
  // The lights, every one turned at once about its own two axes: a direction about itself, a
  // position about the object's centre.
  for (int axis = 0; axis < 2 && !state.lights.empty(); ++axis) {
    scene::SceneState changed = state;
    for (scene::LightState& light : changed.lights) {
      if (light.kind == spec::LightKind::directional) {
        const auto [a, b] = perpendicular_axes(light.direction);
        light.direction = rotation(axis == 0 ? a : b, degrees) * light.direction;
      } else {
        const glm::vec3 offset = light.position - centre;
        const auto [a, b] = perpendicular_axes(offset);
        light.position = centre + rotation(axis == 0 ? a : b, degrees) * offset;
      }
    }
    out.push_back(std::move(changed));
  }
  // The spot cones, widened.
  const bool spots = std::any_of(state.lights.begin(), state.lights.end(),
                                 [](const scene::LightState& l) { return l.kind == spec::LightKind::spot; });
  if (spots) {
    scene::SceneState changed = state;
    for (scene::LightState& light : changed.lights) {
      if (light.kind != spec::LightKind::spot) continue;
      const float angle = std::acos(std::clamp(light.spot_cos_cutoff, -1.0f, 1.0f));
      light.spot_cos_cutoff = std::cos(std::min(angle + glm::radians(degrees), glm::pi<float>()));
    }
    out.push_back(std::move(changed));
  }
  // The normals: the normal matrix turned about two axes of the lighting space.
  for (const glm::vec3& axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}) {
    scene::SceneState changed = state;
    changed.normal_matrix = rotation(axis, degrees) * state.normal_matrix;
    out.push_back(std::move(changed));
  }
  // The view: the object turned about its own centre (positions and normals together), so the
  // view vector meets every point at a slightly different angle.
  for (const glm::vec3& axis : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}) {
    scene::SceneState changed = state;
    const glm::mat4 turn = glm::translate(glm::mat4(1.0f), centre) *
                           glm::rotate(glm::mat4(1.0f), glm::radians(degrees), axis) *
                           glm::translate(glm::mat4(1.0f), -centre);
    if (in_view) {
      changed.model_view = turn * state.model_view;
      changed.model = glm::inverse(state.view) * changed.model_view;
    } else {
      changed.model = turn * state.model;
      changed.model_view = state.view * changed.model;
    }
    changed.normal_matrix = rotation(axis, degrees) * state.normal_matrix;
    out.push_back(std::move(changed));
  }
  // The exponent.
  if (task.interface.find(Role::shininess)) {
    scene::SceneState changed = state;
    changed.material.shininess = state.material.shininess * (1.0f + degrees / 100.0f);
    out.push_back(std::move(changed));
  }
  return out;
}

}  // namespace grader::plan
