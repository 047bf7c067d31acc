// `check --watch`: grades again each time one of the shader files is saved.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace grader::runner {

// What changes when a file is saved: the modification time and size of each of `files`
// ("-" for a time that cannot be read).
std::string file_stamp(const std::vector<std::string>& files);

// Calls `grade` at once, then again whenever file_stamp(files) changes (looked at every
// `interval`), until *stop is nonzero (Ctrl-C).
void watch_files(const std::vector<std::string>& files, const std::function<void()>& grade,
                 const volatile int* stop,
                 std::chrono::milliseconds interval = std::chrono::milliseconds(300));

}  // namespace grader::runner
