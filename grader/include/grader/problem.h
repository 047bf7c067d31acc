// Problems: errors a person can cause (a task file, a mesh, a submission), as values with a
// location. They are collected and reported; they never cross the library boundary as throws.
#pragma once

#include <expected>
#include <string>
#include <vector>

namespace grader {

// A place in a file a person wrote. line and column are 1-based; 0 means unknown.
struct SourceLoc {
  std::string file;
  int line = 0;
  int column = 0;
};

struct Problem {
  SourceLoc where;
  std::string message;
};

// "file:line:column: message", leaving out the parts that are unknown.
std::string format_location(const SourceLoc& where);
std::string format_problem(const Problem& problem);

template <typename T>
using Result = std::expected<T, Problem>;

inline std::unexpected<Problem> fail(SourceLoc where, std::string message) {
  return std::unexpected(Problem{std::move(where), std::move(message)});
}

}  // namespace grader
