// The JSON report of CONTRACT.md section 4.
#pragma once

#include <nlohmann/json.hpp>

#include "grader/grader.h"

namespace grader::report {

nlohmann::json to_json(const Report& report);
// Writes `text` to `path` through a temporary file and a rename, so no reader ever sees half
// of it. Returns an error message, or an empty string.
std::string write_file_atomically(const std::string& path, const std::string& text);

}  // namespace grader::report
