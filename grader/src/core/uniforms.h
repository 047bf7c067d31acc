// Uniform values as the grader sets them: plain data from the planner to the engine.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace grader {

// int last: what it is set with (glUniform1i) also sets a bool; appended, so that the cache
// keys of the other kinds (which hash the index) stay as they were.
// vec4 after it: a light position with its w (plan::bind), set as a vec3 where the shader
// declares one.
using UniformData = std::variant<float, glm::vec3, glm::mat3, glm::mat4, int, glm::vec4>;

struct UniformValue {
  std::string name;
  UniformData value;
};

using UniformSet = std::vector<UniformValue>;

// Sets or replaces one value by name.
void set_uniform(UniformSet& set, const std::string& name, UniformData value);
const UniformData* find_uniform(const UniformSet& set, const std::string& name);

}  // namespace grader
