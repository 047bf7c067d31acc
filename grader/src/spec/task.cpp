// The task's queries: what grading it needs and what its parts are called, from the plain data
// that task_toml.cpp reads (grader/task.h, spec/task.h). Nothing here reads a file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/limits.h"
#include "spec/task.h"

namespace grader::spec {

std::vector<NeededRole> needed_roles(const Task& task) {
  const Interface& in = task.interface;
  std::vector<NeededRole> out;
  auto need = [&](Role role, std::string why, int light = 0) {
    for (const NeededRole& n : out)
      if (n.role == role && n.light == light) return;
    out.push_back({role, light, std::move(why)});
  };
  // The object is placed and projected by one of four ways of splitting the matrices: a
  // model-view-projection matrix; a view-projection matrix beside the model matrix; the
  // projection beside a model-view matrix; or the three apart. The lighting space's own
  // matrix (model_view in view space, model in world space) is asked for below.
  if (in.find(Role::model_view_projection)) {
    need(Role::model_view_projection, "the object is placed and projected with it");
  } else if (in.find(Role::view_projection)) {
    need(Role::view_projection, "the object is projected with it");
    need(Role::model, "the object is placed with it");
  } else {
    need(Role::projection, "every position is projected");
    if (in.find(Role::model_view)) {
      need(Role::model_view, "the object is placed with it");
    } else {
      need(Role::model, "the object is placed with it");
      need(Role::view, "the object is placed with it");
    }
  }
  const bool specular = task.judged(Term::specular) != nullptr;
  const bool placed_in_view = in.find(Role::model_view) || (in.find(Role::model) && in.find(Role::view));
  const bool shaded = task.model.headlight || task.judged(Term::diffuse) || task.judged(Term::specular);
  if (in.space == Space::view && !placed_in_view && shaded)
    need(Role::model_view, "this task lights in view space, where positions and normals are turned by it");
  if (in.space == Space::world) {
    need(Role::model, "this task lights in world space");
    if (specular || task.model.headlight)
      need(Role::camera_position, "in world space the view vector starts at the camera");
  }
  if (task.model.headlight) {
    need(Role::kd, "the headlight shades with kd");
    return out;
  }
  for (Term term : kLightingTerms) {
    if (!task.judged(term)) continue;
    const std::string why = std::string("the task judges the ") + term_name(term) + " term";
    for (const RoleInfo& info : roles())
      if (info.term == term && !info.per_light) need(info.role, why);
  }
  for (const LightSetup& setup : task.lights)
    for (std::size_t i = 0; i < setup.lights.size(); ++i) {
      const Light& light = setup.lights[i];
      const int slot = static_cast<int>(i);
      const std::string why =
          std::string("light '") + setup.name + "' has a " + light_kind_name(light.kind) + " light";
      for (Term term : {Term::ambient, Term::diffuse, Term::specular}) {
        if (!task.judged(term)) continue;
        const std::string judged = std::string("the task judges the ") + term_name(term) + " term";
        if (in.shared_light_colour()) {
          need(Role::light_colour, judged, slot);
          continue;
        }
        if (term == Term::ambient && !task.model.ambient_per_light) continue;  // ka alone
        if (term != Term::ambient && in.shares_intensity(term)) {
          need(Role::light_intensity, judged, slot);
          continue;
        }
        for (const RoleInfo& info : roles())
          if (info.term == term && info.per_light) need(info.role, judged, slot);
      }
      // Where the light is matters to the terms that depend on it.
      const bool placed = task.judged(Term::diffuse) || task.judged(Term::specular) ||
                          (task.judged(Term::ambient) && task.model.ambient_attenuated);
      if (!placed) continue;
      // A vec4 light position carries a directional light too (w = 0).
      if (light.kind == LightKind::directional && !in.find(Role::light_position, slot))
        need(Role::light_direction, why, slot);
      if (light.kind == LightKind::point || light.kind == LightKind::spot) need(Role::light_position, why, slot);
      if (light.kind == LightKind::spot) {
        need(Role::spot_direction, why, slot);
        need(Role::spot_exponent, why, slot);
        need(in.find(Role::spot_cutoff_degrees, slot) ? Role::spot_cutoff_degrees : Role::spot_cos_cutoff,
             why, slot);
      }
      if (task.model.attenuation && (light.kind == LightKind::point || light.kind == LightKind::spot))
        for (Role role : {Role::attenuation_constant, Role::attenuation_linear, Role::attenuation_quadratic})
          need(role, "[model] has attenuation = true", slot);
    }
  return out;
}

const std::string& parameter_value(const MistakeParameter& parameter, const std::string& value) {
  return value.empty() ? parameter.values.front() : value;
}

std::string parameter_label(const MistakeParameter& parameter, const std::string& value) {
  for (std::size_t i = 0; i < parameter.values.size() && i < parameter.labels.size(); ++i)
    if (parameter.values[i] == value) return parameter.labels[i];
  return value;
}

std::string glsl_float(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.7g", value);
  std::string out = text;
  if (out.find_first_of(".en") == std::string::npos) out += ".0";
  return out;
}

std::string with_parameter_value(const std::string& text, const Mistake& mistake, const std::string& value) {
  static constexpr std::string_view kPlaceholder = "{value}";
  if (!mistake.parameter) return text;
  const std::string label = parameter_label(*mistake.parameter, value);
  std::string out;
  for (std::size_t at = 0;;) {
    const std::size_t found = text.find(kPlaceholder, at);
    out.append(text, at, found == std::string::npos ? std::string::npos : found - at);
    if (found == std::string::npos) return out;
    out += label;
    at = found + kPlaceholder.size();
  }
}

std::string glsl_spelling(const GlslVersion& version) {
  return std::to_string(version.number) + (version.es ? " es" : " core");
}

std::string setup_label(const SetupName& name) { return name.empty() ? "" : name.scene + "/" + name.light; }

std::string describe_setup(const Task& task, const SetupName& name) {
  std::string scene, light;
  for (const Scene& s : task.scenes)
    if (s.name == name.scene) scene = s.description;
  if (const LightSetup* l = task.light(name.light)) light = l->description;
  if (light.empty()) return scene;
  return scene.empty() ? "light: " + light : scene + "; light: " + light;
}

const char* term_name(Term term) {
  switch (term) {
    case Term::ambient:
      return "ambient";
    case Term::diffuse:
      return "diffuse";
    case Term::specular:
      return "specular";
    case Term::emission:
      return "emission";
    case Term::geometry:
      return "geometry";
  }
  return "?";
}

std::optional<Term> parse_term(const std::string& name) {
  for (Term term : {Term::ambient, Term::diffuse, Term::specular, Term::emission, Term::geometry})
    if (name == term_name(term)) return term;
  return std::nullopt;
}

const char* light_kind_name(LightKind kind) {
  switch (kind) {
    case LightKind::directional:
      return "directional";
    case LightKind::point:
      return "point";
    case LightKind::spot:
      return "spot";
    case LightKind::headlight:
      return "headlight";
  }
  return "?";
}

const JudgedTerm* Task::judged(Term term) const {
  for (const JudgedTerm& judged_term : terms)
    if (judged_term.term == term) return &judged_term;
  return nullptr;
}

const LightSetup* Task::light(const std::string& light_name) const {
  for (const LightSetup& entry : lights)
    if (entry.name == light_name) return &entry;
  return nullptr;
}

int scene_resolution(const Task& task, const Scene& scene, int resolution) {
  if (scene.resolution <= 0 || task.resolution <= 0) return resolution;
  const double scaled = static_cast<double>(scene.resolution) * resolution / task.resolution;
  return std::max(16, static_cast<int>(std::lround(scaled)));
}

namespace {

// The memory grading needs at `resolution`: every setup's renders at its scene's size.
std::size_t grading_bytes(const Task& task, int resolution) {
  std::size_t pixels = 0;
  for (const Scene& scene : task.scenes) {
    const auto side = static_cast<std::size_t>(scene_resolution(task, scene, resolution));
    pixels += scene.lights.size() * side * side;
  }
  return kBaseGradingBytes + pixels * kBytesPerPixelAndSetup;
}

}  // namespace

std::optional<OwnSizeCap> own_size_cap(const Task& task, std::size_t memory_bytes) {
  int largest = 0;
  for (const Scene& scene : task.scenes) largest = std::max(largest, scene.resolution);
  if (largest <= 0) return std::nullopt;
  Task capped = task;
  int cap = largest / 16 * 16;
  for (; cap >= 16; cap -= 16) {
    for (std::size_t s = 0; s < task.scenes.size(); ++s)
      capped.scenes[s].resolution = task.scenes[s].resolution > 0 ? std::min(task.scenes[s].resolution, cap) : 0;
    if (grading_bytes(capped, task.resolution) <= memory_bytes) break;
  }
  if (cap < 16) return std::nullopt;
  OwnSizeCap out{cap, {}};
  for (std::size_t s = 0; s < task.scenes.size(); ++s)
    if (task.scenes[s].resolution > cap) out.scenes.push_back(s);
  std::stable_sort(out.scenes.begin(), out.scenes.end(), [&](std::size_t a, std::size_t b) {
    return task.scenes[a].resolution > task.scenes[b].resolution;
  });
  return out;
}

Result<void> check_memory(const Task& task, int resolution, std::size_t memory_bytes) {
  if (memory_bytes == 0) return {};
  std::size_t setups = 0;
  for (const Scene& scene : task.scenes) setups += scene.lights.size();
  if (setups == 0 || resolution <= 0) return {};
  const std::size_t needed = grading_bytes(task, resolution);
  if (needed <= memory_bytes) return {};
  // The largest resolution (a multiple of 16) whose renders fit.
  int fits = resolution / 16 * 16;
  while (fits >= 16 && grading_bytes(task, fits) > memory_bytes) fits -= 16;
  return fail("grading " + std::to_string(setups) + " scene x light setups at " + std::to_string(resolution) +
              " px needs about " + std::to_string(needed >> 20) + " MB of memory, more than the " +
              std::to_string(memory_bytes >> 20) + " MB a grading process may use" +
              (fits >= 16 ? ": " + std::to_string(fits) + " px is the most that fits (or use fewer setups)"
                          : ": the GL driver and the grader alone need about " +
                                std::to_string(kBaseGradingBytes >> 20) + " MB"));
}

}  // namespace grader::spec
