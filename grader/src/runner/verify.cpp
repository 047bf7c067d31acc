#include "runner/verify.h"

#include <algorithm>

#include "runner/session.h"

namespace grader::runner {

bool TaskVerification::ok() const {
  return std::all_of(rows.begin(), rows.end(), [](const VerifyRow& row) { return row.outcome.matches; });
}

std::expected<TaskVerification, GraderError> verify_task(
    const spec::Task& task, const std::vector<Sample>& samples, const CheckOptions& options,
    const std::function<void(const VerifyRow&)>& on_row) {
  auto session = Session::open(task, options);
  if (!session) return std::unexpected(session.error());
  TaskVerification result;
  result.task = task.name;
  result.renderer = (*session)->renderer();

  std::vector<Sample> work;
  work.push_back({task.name, "(reference)", task.reference_dir, "the reference solution", "pass", {}});
  for (const Sample& sample : samples)
    if (sample.task == task.name) work.push_back(sample);
  for (const Sample& sample : work) {
    const Report report = (*session)->check(Submission{sample.folder, "", ""});
    VerifyRow row{sample, compare_with_expectation(sample, report), report.seconds};
    if (on_row) on_row(row);
    result.rows.push_back(std::move(row));
  }
  return result;
}

}  // namespace grader::runner
