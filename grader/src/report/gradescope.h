// Gradescope's autograder results.json (its "Autograder specifications"): the submission's
// score, and each judged term as a test with its score, max_score, status, output and
// visibility.
#pragma once

#include <nlohmann/json.hpp>

#include "grader/grader.h"

namespace grader::report {

nlohmann::json gradescope_results(const Report& report);

}  // namespace grader::report
