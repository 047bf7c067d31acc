// The short human summary printed on the terminal.
#pragma once

#include <map>
#include <string>

#include "grader/grader.h"

namespace grader::report {

// Diagnostics as "file:line:column: error: message" (editors jump to these), then the verdict,
// each term, and each finding with its hint. `colour` adds ANSI colours.
// `paths`: how to print a diagnostic's file (the report's name for it -> the path as the user
// gave it, so that an editor run from the same place can jump to it); a file not in it is
// printed by its name.
std::string summary(const Report& report, bool colour, const std::map<std::string, std::string>& paths = {});

}  // namespace grader::report
