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
  const bool colour = role == Role::ka || role == Role::kd || role == Role::ks || role == Role::ke ||
                      role == Role::light_ambient || role == Role::light_diffuse ||
                      role == Role::light_specular || role == Role::light_colour;
  return colour && glsl_type == "vec4";
}

bool Interface::shared_light_colour() const { return find(Role::light_colour) != nullptr; }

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
