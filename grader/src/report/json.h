// The JSON report of docs/report.md section 4.
#pragma once

#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "grader/grader.h"
#include "report/names.h"

namespace grader::report {

nlohmann::json to_json(const Report& report);
// The command that grades the same files again: "grader check phong submissions/phong/x".
std::string reproduce_command(const Report& report);

// The text of a JSON document, indented by 2, with a final line break. It never throws: a
// string that is not valid UTF-8 (what a student wrote, a compiler's message quoting one byte of
// a character, a folder name in another encoding) has each bad byte written as U+FFFD. Every
// JSON file the grader writes goes through this.
std::string dump_json(const nlohmann::json& document);
// `document` with every string and key made valid UTF-8 (report::valid_utf8), for writers that
// hand the document on rather than dump it.
nlohmann::json with_valid_utf8(nlohmann::json document);
// Writes `text` to `path` through a temporary file and a rename, so no reader ever sees half
// of it; the folders above it are made.
Result<void> write_file_atomically(const std::string& path, const std::string& text);
// The same for any writer: `write` fills the temporary it is given (named after `path`, with
// ".tmp<pid>" before the extension, which it keeps), which is then renamed to `path`; on failure
// the temporary is removed. Unlike write_file_atomically it creates no folder.
Result<void> write_atomically(const std::string& path,
                              const std::function<Result<void>(const std::string& temporary)>& write);

}  // namespace grader::report
