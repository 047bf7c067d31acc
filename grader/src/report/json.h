// The JSON report of CONTRACT.md section 4.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "grader/grader.h"

namespace grader::report {

nlohmann::json to_json(const Report& report);
// Writes `text` to `path` through a temporary file and a rename, so no reader ever sees half
// of it; the folders above it are made. Returns an error message, or an empty string.
std::string write_file_atomically(const std::string& path, const std::string& text);
// The same for any writer: `write` fills the temporary it is given (named after `path`, with
// ".tmp<pid>" before the extension, which it keeps), which is then renamed to `path`; on failure
// the temporary is removed. Unlike write_file_atomically it creates no folder. Returns an error
// message, or an empty string.
std::string write_atomically(const std::string& path,
                             const std::function<std::string(const std::string& temporary)>& write);

}  // namespace grader::report
