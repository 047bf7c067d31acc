// What `grader init` prints: each guess and what it was guessed from, the models the oracle
// tried (the chosen one first), the written task's verification, and what to do next.
#pragma once

#include <ostream>

#include "init/init.h"

namespace grader::console {

// Runs init and prints as above; the outcome (or the problem, which the caller prints).
Result<init::InitOutcome> init(const init::InitRequest& request, std::ostream& out);

}  // namespace grader::console
