// For tests that build a task in code: the interface and model that the shipped tasks declare
// in their task files (the course framework's uniform and attribute names, view space).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "spec/task.h"

namespace grader::testing {

inline spec::Interface course_framework_interface() {
  using spec::Role;
  spec::Interface in;
  in.space = spec::Space::view;
  const std::vector<std::pair<Role, std::string>> names = {{Role::projection, "uProjectionMatrix"},
                                                           {Role::model_view, "uModelViewMatrix"},
                                                           {Role::normal_matrix, "uNormalMatrix"},
                                                           {Role::ka, "uKa"},
                                                           {Role::kd, "uKd"},
                                                           {Role::ks, "uKs"},
                                                           {Role::ke, "uKe"},
                                                           {Role::shininess, "uShininess"},
                                                           {Role::light_ambient, "uLightAmbient"},
                                                           {Role::light_diffuse, "uLightDiffuse"},
                                                           {Role::light_specular, "uLightSpecular"},
                                                           {Role::light_position, "uLightPosition"},
                                                           {Role::light_direction, "uLightDirection"},
                                                           {Role::spot_cos_cutoff, "uSpotCosCutoff"},
                                                           {Role::spot_exponent, "uSpotExponent"}};
  for (const auto& [role, name] : names) in.uniforms.push_back({role, 0, name, {}});
  in.light_slots = 1;
  in.position = {"aPosition", -1, {}};
  in.normal = {"aNormal", -1, {}};
  in.texcoord = {"aTexCoord", -1, {}};  // fed by the framework, read by none of the references
  return in;
}

// A task in code with the course framework's interface and a Phong model.
inline spec::Task course_framework_task() {
  spec::Task task;
  task.interface = course_framework_interface();
  return task;
}

}  // namespace grader::testing
