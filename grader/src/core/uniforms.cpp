#include "core/uniforms.h"

namespace grader {

void set_uniform(UniformSet& set, const std::string& name, UniformData value) {
  for (UniformValue& entry : set) {
    if (entry.name == name) {
      entry.value = std::move(value);
      return;
    }
  }
  set.push_back({name, std::move(value)});
}

const UniformData* find_uniform(const UniformSet& set, const std::string& name) {
  for (const UniformValue& entry : set)
    if (entry.name == name) return &entry.value;
  return nullptr;
}

}  // namespace grader
