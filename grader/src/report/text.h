// The short human summary printed on the terminal.
#pragma once

#include <string>

#include "grader/grader.h"

namespace grader::report {

// Diagnostics as "file:line:column: error: message" (editors jump to these), then the verdict,
// each term, and each finding with its hint. `colour` adds ANSI colours.
std::string summary(const Report& report, bool colour);

}  // namespace grader::report
