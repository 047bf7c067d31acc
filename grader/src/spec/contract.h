// The uniforms of docs/interface.md section 3: their GLSL types and, for the lighting ones, the
// term they carry. Plain data.
#pragma once

#include <optional>
#include <span>
#include <string>

#include "spec/task.h"

namespace grader::spec {

enum class UniformRole { transform, material, light, exponent };

struct ContractUniform {
  const char* name;
  const char* type;  // GLSL type
  UniformRole role;
  std::optional<Term> term;  // the lighting term it carries, if any
};

inline constexpr ContractUniform kContractUniforms[] = {
    {"uProjectionMatrix", "mat4", UniformRole::transform, std::nullopt},
    {"uModelViewMatrix", "mat4", UniformRole::transform, std::nullopt},
    {"uNormalMatrix", "mat3", UniformRole::transform, std::nullopt},
    {"uKa", "vec3", UniformRole::material, Term::ambient},
    {"uKd", "vec3", UniformRole::material, Term::diffuse},
    {"uKs", "vec3", UniformRole::material, Term::specular},
    {"uKe", "vec3", UniformRole::material, Term::emission},
    {"uShininess", "float", UniformRole::exponent, Term::specular},
    {"uLightAmbient", "vec3", UniformRole::light, Term::ambient},
    {"uLightDiffuse", "vec3", UniformRole::light, Term::diffuse},
    {"uLightSpecular", "vec3", UniformRole::light, Term::specular},
    {"uLightPosition", "vec3", UniformRole::light, std::nullopt},
    {"uLightDirection", "vec3", UniformRole::light, std::nullopt},
    {"uSpotCosCutoff", "float", UniformRole::light, std::nullopt},
    {"uSpotExponent", "float", UniformRole::light, std::nullopt},
};

inline const ContractUniform* find_contract_uniform(const std::string& name) {
  for (const ContractUniform& u : kContractUniforms)
    if (name == u.name) return &u;
  return nullptr;
}

// The uniforms whose zeroing switches a lighting term off: its coefficient and its light.
inline std::span<const char* const> term_switches(Term term) {
  static const char* const ambient[] = {"uKa", "uLightAmbient"};
  static const char* const diffuse[] = {"uKd", "uLightDiffuse"};
  static const char* const specular[] = {"uKs", "uLightSpecular"};
  static const char* const emission[] = {"uKe"};
  switch (term) {
    case Term::ambient:
      return ambient;
    case Term::diffuse:
      return diffuse;
    case Term::specular:
      return specular;
    case Term::emission:
      return emission;
    case Term::geometry:
      break;
  }
  return {};
}

}  // namespace grader::spec
