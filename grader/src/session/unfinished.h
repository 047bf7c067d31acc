// The report of a submission whose grading did not finish: it ran past the time limit (an
// endless loop), or the compiler or driver crashed on it. Written by whoever watched it end.
#pragma once

#include <string>

#include "grader/grader.h"

namespace grader::runner {

// A report for `submission` with every judged term untested and no score yet.
Report untested_report(const spec::Task& task, const std::string& submission);

// Why grading did not finish.
enum class Unfinished { timed_out, out_of_memory, crashed };

Report unfinished_report(const spec::Task& task, const std::string& submission, Unfinished why,
                         double timeout_seconds, const std::string& what_happened);

// The report of a student folder that is itself a link: not followed, so not graded.
Report linked_folder_report(const spec::Task& task, const std::string& student);

}  // namespace grader::runner
