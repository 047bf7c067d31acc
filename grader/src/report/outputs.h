// The files of one report, written by one function for every command that writes them: `check`
// (its --json, --out, --gradescope and --prairielearn), `grade`'s workers and its coordinator
// (each student's folder). Whoever writes them, the same report gives the same files.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grader/grader.h"
#include "grader/problem.h"

namespace grader::report {

// One output file, written whole or not at all (write_file_atomically), or standard output for
// "-": what every output-file option of the commands takes.
Result<void> write_output(const std::string& path, const std::string& text);

// Where each file goes; an empty path is not written, "-" is standard output.
struct OutputFiles {
  std::string html;          // the HTML report (submission_html)
  std::string gradescope;    // Gradescope's results.json
  std::string prairielearn;  // PrairieLearn's results.json, with the pictures in images_dir
  std::string images_dir;    // where the report's pictures were written (prairielearn_pictures)
  std::vector<std::string> json;  // the JSON report, to each of these
  // Written into the JSON report as "inputs" when not null (`grade`: what it was made from).
  nlohmann::json inputs;
};

// Writes the files in the order above, each whole or not at all (write_file_atomically): the
// JSON report comes last, so that its presence means every other file is there. Stops at the
// first file that cannot be written and says which.
Result<void> write_outputs(const Report& report, const OutputFiles& files);

}  // namespace grader::report
