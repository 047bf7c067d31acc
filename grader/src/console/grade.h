// What `grader grade` prints for people: its progress while the class is graded, and the
// totals at the end.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "classroom/bulk.h"
#include "report/summary.h"

namespace grader::console {

// The progress on `err`: on a terminal (`tty`) one line kept up to date, else a line per
// submission; resuming and stopping in words.
std::function<void(const runner::GradeProgress&)> progress_printer(bool tty, std::ostream& err);

// The last lines: the verdicts counted, and where the reports and the summary are.
void print_grade_totals(const std::vector<report::StudentRow>& rows, const std::string& suffix,
                        const std::string& out_dir, std::ostream& out);

}  // namespace grader::console
