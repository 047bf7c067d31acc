// `grader verify`: CI for the tasks. The reference passes its own task, and every sample
// submission gets the verdict and the wrong terms it is labelled with.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "grader/grader.h"
#include "runner/samples.h"

namespace grader::runner {

struct VerifyRow {
  Sample sample;          // for the reference check: name "(reference)", verdict "pass"
  SampleOutcome outcome;
  double seconds = 0;
};

struct TaskVerification {
  std::string task;
  std::string renderer;
  std::vector<VerifyRow> rows;
  bool ok() const;
};

// Verifies one task against the samples under `samples_root`; `on_row` sees each row as it is
// done. A task whose reference does not build is a GraderError.
std::expected<TaskVerification, GraderError> verify_task(
    const spec::Task& task, const std::vector<Sample>& samples, const CheckOptions& options,
    const std::function<void(const VerifyRow&)>& on_row);

}  // namespace grader::runner
