// Speed against error: the settings of a check varied one at a time from the task's own, each
// point verified in a fresh process with an empty render cache (checks/verify.h judges it) and
// then timed per submission over the samples.
#pragma once

#include <expected>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/bench.h"
#include "checks/samples.h"
#include "spec/task.h"

namespace grader::bench {

Result<nlohmann::json> sweep_task(const spec::Task& task, const std::vector<runner::Sample>& samples,
                                  const BenchOptions& options, const std::string& cache_dir,
                                  std::ostream& out);

// The smallest set of setups ("scene/light") that holds, for every mistake, one setup that
// detects it; `detected_by` holds each mistake's setups (mistakes no setup detects are skipped).
std::vector<std::string> smallest_detecting_set(const std::vector<std::string>& setups,
                                                const std::vector<std::vector<std::string>>& detected_by);

}  // namespace grader::bench
