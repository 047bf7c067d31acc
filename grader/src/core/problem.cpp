#include "grader/problem.h"

namespace grader {

std::string format_location(const SourceLoc& where) {
  std::string out = where.file.empty() ? std::string("<input>") : where.file;
  if (where.line > 0) {
    // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on ":" + std::string.
    out += ':';
    out += std::to_string(where.line);
    if (where.column > 0) {
      out += ':';
      out += std::to_string(where.column);
    }
  }
  return out;
}

std::string format_problem(const Problem& problem) {
  if (problem.where.file.empty() && problem.where.line == 0) return problem.message;  // in no file
  return format_location(problem.where) + ": " + problem.message;
}

}  // namespace grader

#include "grader/finding.h"

namespace grader {

const char* severity_name(Severity severity) {
  switch (severity) {
    case Severity::error:
      return "error";
    case Severity::warning:
      return "warning";
    case Severity::info:
      return "info";
  }
  return "?";
}

}  // namespace grader
