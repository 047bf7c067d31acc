// Checks a compiled program's interface against the task: the attributes the grader feeds,
// the colour output, the uniform types of docs/interface.md and the uniforms the task requires.
#pragma once

#include <string>
#include <vector>

#include "frontend/frontend.h"
#include "grader/finding.h"
#include "spec/task.h"

namespace grader::frontend {

// A uniform the shaders use that the task neither declares nor fixes: the grader never sets it.
struct UnsetUniform {
  std::string name;
  std::string nearest;  // the declared uniform one or two edits away, if exactly one is
  bool zero = true;     // no initializer: it stays zero
};

struct InterfaceCheck {
  bool drivable = true;      // false: interface_error, nothing can be rendered
  std::string color_output;  // the fragment output to bind at location 0
  std::vector<Finding> findings;
  std::vector<UnsetUniform> unset;
};

InterfaceCheck check_interface(const Analysis& analysis, const spec::Task& task);

}  // namespace grader::frontend
