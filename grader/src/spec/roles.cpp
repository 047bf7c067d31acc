// The roles of the values the grader sets (grader/task.h), and lookups in a declared interface.
#include <algorithm>

#include "spec/task.h"

namespace grader::spec {

const std::vector<RoleInfo>& roles() {
  static const std::vector<RoleInfo> table = {
      {Role::projection, "projection", "mat4", false, std::nullopt},
      {Role::view, "view", "mat4", false, std::nullopt},
      {Role::model, "model", "mat4", false, std::nullopt},
      {Role::model_view, "model_view", "mat4", false, std::nullopt},
      {Role::normal_matrix, "normal_matrix", "mat3", false, std::nullopt},
      {Role::camera_position, "camera_position", "vec3", false, std::nullopt},
      {Role::ka, "ka", "vec3", false, Term::ambient},
      {Role::kd, "kd", "vec3", false, Term::diffuse},
      {Role::ks, "ks", "vec3", false, Term::specular},
      {Role::ke, "ke", "vec3", false, Term::emission},
      {Role::shininess, "shininess", "float", false, Term::specular},
      {Role::object_colour, "object_colour", "vec3", false, std::nullopt},
      {Role::light_ambient, "light_ambient", "vec3", true, Term::ambient},
      {Role::light_diffuse, "light_diffuse", "vec3", true, Term::diffuse},
      {Role::light_specular, "light_specular", "vec3", true, Term::specular},
      {Role::light_colour, "light_colour", "vec3", true, std::nullopt},
      {Role::light_position, "light_position", "vec3", true, std::nullopt},
      {Role::light_direction, "light_direction", "vec3", true, std::nullopt},
      {Role::spot_direction, "spot_direction", "vec3", true, std::nullopt},
      {Role::spot_cos_cutoff, "spot_cos_cutoff", "float", true, std::nullopt},
      {Role::spot_cutoff_degrees, "spot_cutoff_degrees", "float", true, std::nullopt},
      {Role::spot_exponent, "spot_exponent", "float", true, std::nullopt},
      {Role::attenuation_constant, "attenuation_constant", "float", true, std::nullopt},
      {Role::attenuation_linear, "attenuation_linear", "float", true, std::nullopt},
      {Role::attenuation_quadratic, "attenuation_quadratic", "float", true, std::nullopt},
      {Role::model_view_projection, "model_view_projection", "mat4", false, std::nullopt},
      {Role::view_projection, "view_projection", "mat4", false, std::nullopt},
      {Role::light_intensity, "light_intensity", "vec3", true, std::nullopt},
      {Role::light_count, "light_count", "int", false, std::nullopt},
  };
  return table;
}

const RoleInfo& role_info(Role role) { return roles()[static_cast<std::size_t>(role)]; }

std::optional<Role> parse_role(const std::string& name) {
  for (const RoleInfo& info : roles())
    if (name == info.name) return info.role;
  return std::nullopt;
}

const UniformBinding* Interface::find(Role role, int light) const {
  for (const UniformBinding& b : uniforms)
    if (b.role == role && b.light == light) return &b;
  return nullptr;
}

const UniformBinding* Interface::find_name(const std::string& glsl_name) const {
  for (const UniformBinding& b : uniforms)
    if (b.name == glsl_name) return &b;
  return nullptr;
}

bool role_accepts(Role role, const std::string& glsl_type) {
  if (glsl_type == role_info(role).type) return true;
  const bool strength = role == Role::ka || role == Role::kd || role == Role::ks || role == Role::ke ||
                        role == Role::light_ambient || role == Role::light_diffuse ||
                        role == Role::light_specular || role == Role::light_colour ||
                        role == Role::light_intensity;
  const bool colour = strength || role == Role::object_colour;
  // A vec4 light position: w = 1 for a point or spot light, 0 for a directional one, whose xyz
  // is then the way toward the light (the textbook's Light.Position).
  if (role == Role::light_position && glsl_type == "vec4") return true;
  // A normal matrix declared as a mat4 (WebGL's u_worldInverseTranspose): the 3x3 in its corner.
  if (role == Role::normal_matrix && glsl_type == "mat4") return true;
  return (colour && glsl_type == "vec4") || (strength && glsl_type == "float");
}

bool Interface::constant(Role role) const {
  return std::find(constants.begin(), constants.end(), role) != constants.end();
}

bool Interface::is_free(Role role) const { return std::find(free.begin(), free.end(), role) != free.end(); }

bool Interface::shares_intensity(Term term) const {
  if (shared_light_colour()) return true;
  return (term == Term::diffuse || term == Term::specular) &&
         (find(Role::light_intensity) != nullptr || constant(Role::light_intensity));
}

bool Interface::shared_light_colour() const {
  return find(Role::light_colour) != nullptr || constant(Role::light_colour);
}

std::optional<Role> coefficient_role(Term term) {
  switch (term) {
    case Term::ambient:
      return Role::ka;
    case Term::diffuse:
      return Role::kd;
    case Term::specular:
      return Role::ks;
    case Term::emission:
      return Role::ke;
    case Term::geometry:
      break;
  }
  return std::nullopt;
}

std::optional<glm::vec3> material_value(const Material& m, Role role) {
  switch (role) {
    case Role::ka:
      return m.ka;
    case Role::kd:
      return m.kd;
    case Role::ks:
      return m.ks;
    case Role::ke:
      return m.ke;
    case Role::shininess:
      return glm::vec3(m.shininess);
    case Role::object_colour:
      return m.colour;
    default:
      return std::nullopt;
  }
}

std::optional<glm::vec3> light_value(const Light& l, Role role) {
  switch (role) {
    case Role::light_ambient:
      return l.ambient;
    case Role::light_diffuse:
    case Role::light_colour:
    case Role::light_intensity:
      return l.diffuse;
    case Role::light_specular:
      return l.specular;
    case Role::attenuation_constant:
      return glm::vec3(l.attenuation.x);
    case Role::attenuation_linear:
      return glm::vec3(l.attenuation.y);
    case Role::attenuation_quadratic:
      return glm::vec3(l.attenuation.z);
    case Role::spot_exponent:
      return glm::vec3(l.spot_exponent);
    default:
      return std::nullopt;
  }
}

Result<void> check_grey(const Task& task, Role role) {
  auto grey = [](const glm::vec3& v) { return v.x == v.y && v.y == v.z; };
  for (const Scene& scene : task.scenes)
    if (std::optional<glm::vec3> v = material_value(scene.material, role); v && !grey(*v))
      return fail(std::string("scene '") + scene.name + "' gives " + role_info(role).name + " channels that differ");
  for (const LightSetup& setup : task.lights)
    for (const Light& light : setup.lights)
      if (std::optional<glm::vec3> v = light_value(light, role); v && !grey(*v))
        return fail(std::string("light '") + setup.name + "' gives " + role_info(role).name +
                    " channels that differ");
  return {};
}

std::vector<Term> unswitched_terms(const Task& task) {
  std::vector<Term> out;
  if (!task.judge_as_unswitched.empty()) {
    for (Term term : kLightingTerms)
      if (task.judged(term) && std::find(task.judge_as_unswitched.begin(), task.judge_as_unswitched.end(), term) !=
                                   task.judge_as_unswitched.end())
        out.push_back(term);
    return out;
  }
  const Interface& in = task.interface;
  for (Term term : kLightingTerms) {
    if (!task.judged(term)) continue;
    bool switched = false;
    for (const RoleInfo& info : roles()) {
      if (info.term != term || info.role == Role::shininess) continue;
      // A coefficient always switches its term; a light's intensity per term, unless one colour
      // lights every term.
      if (info.per_light && in.shared_light_colour()) continue;
      for (const UniformBinding& b : in.uniforms)
        if (b.role == info.role) switched = true;
    }
    if (!switched) out.push_back(term);
  }
  return out;
}

std::optional<Term> unswitched_term(const Task& task) {
  const std::vector<Term> held = unswitched_terms(task);
  if (held.empty()) return std::nullopt;
  if (held.size() >= 2 && std::find(held.begin(), held.end(), Term::diffuse) != held.end()) return Term::diffuse;
  return held.front();
}

Result<void> check_unswitched(const Task& task) {
  const std::vector<Term> held = unswitched_terms(task);
  if (held.size() < 2) return {};
  auto has = [&](Term t) { return std::find(held.begin(), held.end(), t) != held.end(); };
  std::string names;
  for (std::size_t i = 0; i < held.size(); ++i)
    names += (i == 0 ? "the " : i + 1 == held.size() ? " and the " : ", the ") + std::string(term_name(held[i]));
  const std::string start = "no uniform switches off " + names +
                            " terms (their strengths are constants of the shader, and one light colour lights "
                            "every term): ";
  const std::string fix = ". Declare the uniform that carries the strength of one of them (ka, kd, ks or ke in "
                          "[interface.uniforms])";
  if (has(Term::ambient) && has(Term::emission))
    return fail(start + "the ambient and the emission terms do not change when the light moves, so nothing tells them "
                   "apart" + fix);
  if (has(Term::ambient) || has(Term::emission)) {
    // Taken out by moving the light where the other terms are dark.
    const std::string term = std::string(has(Term::ambient) ? "ambient" : "emission") + " term" + fix;
    if (task.model.headlight) return fail(start + "the headlight cannot be moved to take out the " + term);
    for (const LightSetup& setup : task.lights) {
      if (setup.lights.empty())
        return fail(start + "light setup '" + setup.name + "' has no light to move, to take out the " + term);
      for (const Light& light : setup.lights)
        if (light.kind == LightKind::headlight)
          return fail(start + "light setup '" + setup.name + "' is a headlight, which cannot be moved to take out the " +
                 term);
    }
    if (has(Term::ambient) && task.model.ambient_attenuated)
      return fail(start + "the ambient term is attenuated ([model] ambient_attenuated), so it changes when the light "
                     "moves" + fix);
  }
  if (has(Term::specular) && task.interface.space == Space::world && !task.interface.find(Role::camera_position))
    return fail(start + "the highlight is taken out by moving the eye, and this task lights in world space without "
                   "a camera_position uniform" + fix);
  return {};
}

const char* fixed_type(const FixedUniform& f) {
  switch (f.value.index()) {
    case 0:
      return "float";
    case 1:
      return "int";
    case 2:
      return "bool";
    default:
      return "vec3";
  }
}

const char* attribute_key(Attribute a) {
  switch (a) {
    case Attribute::position:
      return "position";
    case Attribute::normal:
      return "normal";
    case Attribute::texcoord:
      return "texcoord";
    case Attribute::tangent:
      return "tangent";
  }
  return "?";
}

const AttributeBinding& Interface::attribute(Attribute a) const {
  switch (a) {
    case Attribute::position:
      return position;
    case Attribute::normal:
      return normal;
    case Attribute::texcoord:
      return texcoord;
    case Attribute::tangent:
      return tangent;
  }
  return position;
}

std::vector<Attribute> Interface::declared_attributes() const {
  std::vector<Attribute> out;
  for (Attribute a : {Attribute::position, Attribute::normal, Attribute::texcoord, Attribute::tangent})
    if (attribute(a).declared()) out.push_back(a);
  return out;
}

}  // namespace grader::spec
