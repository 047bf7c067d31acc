// Reading the files a person names (a task file, a mistake's file, a mesh): only a regular
// file, only up to a size that no sane input reaches, never blocking. A FIFO, a device such as
// /dev/zero, a folder or a file of gigabytes is refused at once, with its path and what it is.
#pragma once

#include <cstdint>
#include <string>

#include "grader/problem.h"

namespace grader {

// The whole text of the regular file at `path` (links are followed), at most `max_bytes`
// long. `what` names the file in messages ("task file", "mesh file").
Result<std::string> read_input_file(const std::string& path, std::uintmax_t max_bytes,
                                    const std::string& what);

// What is at `path`, in words, when it is not a regular file that can be read: "does not
// exist", "is a folder, not a file", "is a named pipe (FIFO), not a file", ...; empty when it
// is a regular file.
std::string not_a_regular_file(const std::string& path);

// The largest task file, mistake.toml or expect.toml the grader reads (the shipped task files
// are under 16 KiB) and the largest mesh (a 1M-triangle OBJ is about 60 MiB).
inline constexpr std::uintmax_t kMaxSpecBytes = 1u << 20;
inline constexpr std::uintmax_t kMaxMeshBytes = 128u << 20;

}  // namespace grader
