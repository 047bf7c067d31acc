// Reading a student's shader files without trusting them: size limit, regular files only, no
// link that leaves the submission's folder, text only.
#pragma once

#include <array>
#include <chrono>
#include <expected>
#include <string>
#include <vector>

#include "grader/finding.h"
#include "grader/problem.h"
#include "grader/task.h"

namespace grader::runner {

inline constexpr std::size_t kMaxShaderBytes = 256 * 1024;

// Reads `path` (shown to the student as `display_name`). `folder`, when not empty, is the
// submission folder the file must stay inside, links resolved. A problem comes back as a
// diagnostic for the report.
std::expected<std::string, Diagnostic> read_shader_file(const std::string& path,
                                                        const std::string& display_name,
                                                        const std::string& stage, const std::string& folder);

// A shader's text from elsewhere than a file (an upload), checked as a file's content is: not
// empty, at most kMaxShaderBytes, text GLSL can hold. A problem comes back as a diagnostic at
// the byte where it starts.
std::expected<std::string, Diagnostic> check_shader_text(std::string text, const std::string& display_name,
                                                         const std::string& stage);
// The name an uploaded file is shown by: the last part of the path it came with (a browser may
// send "C:\hw3\phong.frag"), every control character and quote replaced by '_', at most 100
// bytes (cut at a UTF-8 character's start), and `fallback` when nothing is left.
std::string upload_name(const std::string& given, const std::string& fallback);

// The task's two files in one of the grader's own folders (the reference, a library mistake),
// read as a submission's are; the problem says what the folder is (`what`: "reference").
Result<std::array<std::string, 2>> read_task_files(const spec::Task& task, const std::string& folder,
                                                   const std::string& what);
// The reference solution's two files.
inline Result<std::array<std::string, 2>> read_reference(const spec::Task& task) {
  return read_task_files(task, task.reference_dir, "reference");
}

// A library mistake's two files as the grader compiles them: with its parameter's macro defined
// as `value` (right after the #version line) when it has a parameter; `value` empty: its first.
Result<std::array<std::string, 2>> read_mistake_files(const spec::Task& task, const spec::Mistake& mistake,
                                                      const std::string& value);
// `source` with `lines` (each ending in a newline) after its #version line, at the top without one.
std::string insert_after_version(const std::string& source, std::string lines);
// Writes read_mistake_files' two files into `folder` (made when missing) under the task's file
// names: a folder to grade as a submission, as `grader verify` grades each value of a family.
Result<void> write_mistake_files(const spec::Task& task, const spec::Mistake& mistake, const std::string& value,
                                 const std::string& folder);

// Why a submission's shader file could not be had: the diagnostic for the report, and whether
// the file is simply not there (the missing_file verdict) rather than there and unreadable.
struct FileProblem {
  Diagnostic diagnostic;
  bool missing = false;
};

// How much of a submission folder the file search may look at: entries (files and folders)
// and time. Reaching either stops it, and the problem it reports says so.
struct SearchLimits {
  std::size_t entries = 200000;
  std::chrono::milliseconds time{3000};
};

// Where a file of one of `names` (the names a task accepts for a stage, in its order) is inside
// the submission `folder`, as a path relative to it: the folder's own file of the first name
// there, else the one file of any of the names at the shallowest depth below that has one
// (students upload whole project folders: "hw3/", "src/shaders/"). The search goes breadth
// first, never into .git, __MACOSX, node_modules or another hidden folder, follows no link to a
// folder, and stops at `limits`. None or several at that depth: a problem for the report,
// listing what was found (the shader files there, the candidates, a file that differs only in
// case or in spaces at its ends), and saying when the search stopped short, so the student sees
// what to rename, move or remove.
std::expected<std::string, FileProblem> find_shader_file(const std::string& folder,
                                                         const std::vector<std::string>& names,
                                                         const std::string& stage, const SearchLimits& limits);
inline std::expected<std::string, FileProblem> find_shader_file(const std::string& folder,
                                                                const std::vector<std::string>& names,
                                                                const std::string& stage) {
  return find_shader_file(folder, names, stage, SearchLimits{});
}
inline std::expected<std::string, FileProblem> find_shader_file(const std::string& folder, const std::string& name,
                                                                const std::string& stage) {
  return find_shader_file(folder, std::vector<std::string>{name}, stage, SearchLimits{});
}

// A shader file of a submission folder, found (find_shader_file) and read (read_shader_file):
// `name` is its path inside the folder, as diagnostics name it.
struct FolderFile {
  std::string name;
  std::string text;
};
std::expected<FolderFile, FileProblem> read_folder_file(const std::string& folder,
                                                        const std::vector<std::string>& names,
                                                        const std::string& stage);

}  // namespace grader::runner
