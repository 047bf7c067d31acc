// What a task is made of, as one digest: every file of its folder (task.toml, the mistake
// library), of its reference and each mesh file, by path relative to its folder and content.
// The same digest, the same task: every report carries it (for disputes: which task graded
// this), and `grade` compares it to tell a report made from another task spec.
#pragma once

#include <string>

#include "spec/task.h"

namespace grader::runner {

std::string task_digest(const spec::Task& task);

}  // namespace grader::runner
