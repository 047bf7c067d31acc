// Problems: every error the library returns, as a value. One a person causes (a task file, a
// mesh, a submission) names its place; one of the grader's own (no rendering backend, a folder it
// cannot write) has none. They are returned in a Result, collected and reported; they never
// cross the library boundary as throws.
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

// "file:line:column", leaving out the parts that are unknown.
std::string format_location(const SourceLoc& where);
// "file:line:column: message"; the message alone for a problem in no file.
std::string format_problem(const Problem& problem);

// A value or the Problem that stopped it; Result<void> for a step that returns nothing.
template <typename T>
using Result = std::expected<T, Problem>;

inline std::unexpected<Problem> fail(SourceLoc where, std::string message) {
  return std::unexpected(Problem{std::move(where), std::move(message)});
}
// An error that is in no file a person wrote.
inline std::unexpected<Problem> fail(std::string message) { return fail(SourceLoc{}, std::move(message)); }

}  // namespace grader
