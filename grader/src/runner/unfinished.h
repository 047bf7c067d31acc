// The report of a submission whose grading did not finish: it ran past the time limit (an
// endless loop), or the compiler or driver crashed on it. Written by whoever watched it end.
#pragma once

#include <string>

#include "grader/grader.h"

namespace grader::runner {

Report unfinished_report(const spec::Task& task, const std::string& submission, bool timed_out,
                         double timeout_seconds, const std::string& what_happened);

}  // namespace grader::runner
