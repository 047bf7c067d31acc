// What `grader check` leaves behind for people: the report's files where they were asked for,
// and the summary on the terminal.
#pragma once

#include <map>
#include <ostream>
#include <string>

#include "grader/grader.h"
#include "grader/problem.h"

namespace grader::console {

struct CheckOutputs {
  std::string json;          // --json ("-": standard output)
  std::string out_dir;       // --out: report.json, report.html (and the pictures, written by then)
  std::string gradescope;    // --gradescope
  std::string prairielearn;  // --prairielearn
  std::string images_dir;    // where the pictures are: --out, or a scratch folder for PrairieLearn
  bool quiet = false;
  bool colour = false;
  // The files as the user named them, by the name the report gives them (for compile errors).
  std::map<std::string, std::string> paths;
};

// Writes the report's files (report::write_outputs), then, unless quiet or an output goes to
// standard output, prints the summary to `out` and where the pictures are (or how to get
// them). The problem names the file that could not be written.
Result<void> deliver(const Report& report, const CheckOutputs& outputs, std::ostream& out);

}  // namespace grader::console
