// The pages `grader serve` shows: the tasks it offers, and for each task a page where a student
// gives their two files (file inputs or drag and drop), sends them, and sees the report in the
// page (the same HTML report as `check --out`, in a sandboxed frame) with the JSON to download.
// Plain HTML that works with the keyboard alone and reads on a phone; the page's script only
// sends the files and shows the answer.
#pragma once

#include <string>
#include <vector>

namespace grader::serve {

// What a page says of one task.
struct TaskEntry {
  std::string name;   // as in the URL: /tasks/<name>
  std::string title;  // the task file's title
  std::vector<std::string> vertex_names, fragment_names;  // the names its files may have
};

// GET /: every task, by title, linked to its page.
std::string index_page(const std::vector<TaskEntry>& tasks);
// GET /tasks/<name>. `password`: the server asks for the course password (--token-file), so the
// page asks for it once and sends it with every check.
// `max_upload_bytes`: a check's whole request; `max_file_bytes`: one shader file (the page says
// so before it sends a file that is over either).
std::string task_page(const TaskEntry& task, bool password, std::size_t max_upload_bytes,
                      std::size_t max_file_bytes);
// The Content-Security-Policy the pages are sent with: nothing from elsewhere, the checks sent to
// this server only, the report's pictures as data: URIs.
inline constexpr const char* kPagePolicy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:; "
    "connect-src 'self'; frame-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

}  // namespace grader::serve
