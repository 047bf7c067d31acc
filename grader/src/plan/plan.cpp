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

std::optional<Pass> held_pass(const spec::Task& task) {
  const std::vector<spec::Term> held = spec::unswitched_terms(task);
  if (held.empty()) return std::nullopt;
  if (held.size() == 1) return isolated_pass(held.front());
  return Pass{PassKind::held, held, "held"};
}

namespace {

bool contains(const std::vector<spec::Term>& terms, spec::Term term) {
  return std::find(terms.begin(), terms.end(), term) != terms.end();
}

bool judged_from_held(const Pass& pass, const std::vector<spec::Term>& held) {
  if (held.empty() || (pass.kind != PassKind::isolated && pass.kind != PassKind::pair)) return false;
  // A pass that holds every held term is judged as its render is.
  return !std::all_of(held.begin(), held.end(), [&](spec::Term t) { return contains(pass.terms, t); });
}

}  // namespace

std::optional<Pass> base_pass(const spec::Task& task, const Pass& pass) {
  const std::vector<spec::Term> held = spec::unswitched_terms(task);
  if (!judged_from_held(pass, held)) return std::nullopt;
  // Nothing but held terms: made of the held render's parts alone.
  if (std::all_of(pass.terms.begin(), pass.terms.end(), [&](spec::Term t) { return contains(held, t); }))
    return std::nullopt;
  return held_pass(task);
}

std::vector<spec::Term> held_parts(const spec::Task& task, const Pass& pass) {
  const std::vector<spec::Term> held = spec::unswitched_terms(task);
  std::vector<spec::Term> out;
  if (!judged_from_held(pass, held)) return out;
  for (spec::Term term : pass.terms)
    if (contains(held, term)) out.push_back(term);
  return out;
}

bool keeps_dark_light(const spec::Task& task, const Pass& pass) {
  const std::vector<spec::Term> held = spec::unswitched_terms(task);
  if (!judged_from_held(pass, held)) return true;
  // The part that is not a difference of two renders: the light-independent term, or else the
  // diffuse one (spec::unswitched_term), or else the first.
  std::optional<spec::Term> root;
  for (spec::Term t : {spec::Term::ambient, spec::Term::emission})
    if (contains(held, t)) root = t;
  if (!root) root = spec::unswitched_term(task);
  return contains(pass.terms, *root);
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
// `shared`: the term's light intensity is shared with another term
// (spec::Interface::shares_intensity), so only its coefficient goes dark.
void switch_off(scene::SceneState& state, spec::Term term, bool shared) {
  coefficient(state.material, term) = glm::vec3(0.0f);
  if (shared) return;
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
  const std::vector<spec::Term> unswitched = spec::unswitched_terms(task);
  for (spec::Term term : spec::kLightingTerms)
    if (!contains(pass.terms, term) && !contains(unswitched, term))
      switch_off(state, term, task.interface.shares_intensity(term));
  if (pass.kind == PassKind::dark && !unswitched.empty()) {
    state.material.colour = glm::vec3(0.0f);
    for (scene::LightState& light : state.lights) light.ambient = light.diffuse = light.specular = glm::vec3(0.0f);
  }
  if (scale && scale->term != spec::Term::geometry) coefficient(state.material, scale->term) *= scale->factor;
  return state;
}

namespace {

// What the grader sets a role's uniform to: the matrices and the camera of the state, the
// material's values, or those of `light`. One case a role: long because it is one switch.
UniformData role_value(Role role, const scene::SceneState& state, const scene::LightState& light,
                       int light_count) {
  const spec::Material& m = state.material;
  UniformData value = 0.0f;
  switch (role) {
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
    case Role::light_intensity:
      value = light.diffuse;
      break;
    case Role::light_position:
      // w = 1 at a point or spot light's position; w = 0 for a directional light, whose xyz is
      // then the way toward it (a vec3 uniform takes xyz, and a directional light's is 0).
      value = light.kind == spec::LightKind::directional ? glm::vec4(-light.direction, 0.0f)
                                                         : glm::vec4(light.position, 1.0f);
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
    case Role::model_view_projection:
      value = state.projection * state.model_view;
      break;
    case Role::view_projection:
      value = state.projection * state.view;
      break;
    case Role::light_count:
      value = light_count;
      break;
  }
  return value;
}

}  // namespace

UniformSet bind(const spec::Interface& interface, const scene::SceneState& state) {
  UniformSet out;
  out.reserve(interface.uniforms.size());
  const scene::LightState dark{};  // a slot the setup leaves empty: no intensity
  for (const spec::UniformBinding& b : interface.uniforms) {
    const scene::LightState& light = b.light < static_cast<int>(state.lights.size())
                                         ? state.lights[static_cast<std::size_t>(b.light)]
                                         : dark;
    out.push_back({b.name, role_value(b.role, state, light, static_cast<int>(state.lights.size()))});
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

scene::SceneState with_terms(const spec::Task& task, const scene::SceneState& state,
                             const std::vector<spec::Term>& terms) {
  scene::SceneState out = state;
  for (spec::Term term : spec::kLightingTerms)
    if (!contains(terms, term)) switch_off(out, term, task.interface.shares_intensity(term));
  return out;
}

namespace {

// The object's centre in the lighting space, and the unit vector from it to the eye.
std::pair<glm::vec3, glm::vec3> centre_and_eye(const scene::SceneState& state) {
  const bool in_view = state.space == spec::Space::view;
  const glm::vec3 centre = glm::vec3(in_view ? state.model_view[3] : state.model[3]);
  const glm::vec3 to_eye = state.camera_position - centre;
  const float length = glm::length(to_eye);
  return {centre, length > 0 ? to_eye / length : glm::vec3(0, 0, 1)};
}

// Two unit axes perpendicular to `v` (any two, when v is zero).
std::pair<glm::vec3, glm::vec3> perpendicular_axes(const glm::vec3& v) {
  const float length = glm::length(v);
  const glm::vec3 n = length > 0 ? v / length : glm::vec3(0, 0, 1);
  const glm::vec3 helper = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  const glm::vec3 a = glm::normalize(glm::cross(n, helper));
  return {a, glm::cross(n, a)};
}

}  // namespace

std::vector<scene::SceneState> light_probes(const scene::SceneState& state) {
  const auto [centre, to_eye] = centre_and_eye(state);
  const auto [a, b] = perpendicular_axes(to_eye);
  std::vector<scene::SceneState> out;
  for (int k = 0; k < 16; ++k) {
    // Eight across the view, which leave about half of what faces the eye dark each; eight from
    // 45 degrees behind that, which leave all of it dark but what lies near the outline.
    const float angle = glm::radians(45.0f * static_cast<float>(k % 8));
    const glm::vec3 side = std::cos(angle) * a + std::sin(angle) * b;
    const glm::vec3 toward = k < 8 ? side : std::sqrt(0.5f) * (side - to_eye);
    scene::SceneState probe = state;
    for (scene::LightState& light : probe.lights) {
      if (light.kind == spec::LightKind::directional) {
        light.direction = -toward;  // the way the light travels
      } else {
        // Farther than the light was, so that its direction changes little across the object.
        const float distance = std::max(4.0f * glm::length(light.position - centre), 4.0f);
        light.position = centre + distance * toward;
        if (light.kind == spec::LightKind::spot) light.direction = -toward;
      }
    }
    out.push_back(std::move(probe));
  }
  return out;
}

std::vector<glm::vec3> view_probe_eyes(const scene::SceneState& state) {
  const auto [centre, to_eye] = centre_and_eye(state);
  const auto [a, b] = perpendicular_axes(to_eye);
  const float distance = std::max(glm::length(state.camera_position - centre), 1.0f);
  std::vector<glm::vec3> out;
  const float d = std::sqrt(0.5f);
  for (const float tilt : {90.0f, 45.0f})
    for (const glm::vec3& side : {a, -a, b, -b, d * (a + b), d * (a - b), d * (b - a), -d * (a + b)})
      out.push_back(centre + distance * (std::cos(glm::radians(tilt)) * to_eye + std::sin(glm::radians(tilt)) * side));
  out.push_back(centre - distance * to_eye);
  return out;
}

std::vector<scene::SceneState> view_probes(const scene::SceneState& state) {
  std::vector<scene::SceneState> out;
  for (const glm::vec3& eye : view_probe_eyes(state)) {
    scene::SceneState probe = state;
    if (state.space == spec::Space::view) {
      // Everything moves by -eye, so the eye is at the origin again; the projection moves it back.
      const glm::mat4 move = glm::translate(glm::mat4(1.0f), -eye);
      probe.model_view = move * state.model_view;
      probe.view = move * state.view;
      probe.projection = state.projection * glm::translate(glm::mat4(1.0f), eye);
      for (scene::LightState& light : probe.lights)
        if (light.kind != spec::LightKind::directional) light.position -= eye;
    } else {
      probe.camera_position = eye;
    }
    out.push_back(std::move(probe));
  }
  return out;
}

namespace {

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
