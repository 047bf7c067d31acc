// What `grader verify` and `grader mutate` print as they go: the verify table row by row, each
// task's figures (which scene detects which mistake, the diagnosis, the scaling mutants, the
// mutants), the totals, and the JUnit cases of every row; the mutants' lines and JSON.
#pragma once

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "checks/mutate.h"
#include "checks/verify.h"
#include "grader/grader.h"
#include "report/junit.h"

namespace grader::console {

struct VerifyRequest {
  std::vector<std::string> tasks;  // empty: every task (list_tasks)
  std::string samples_root;
  CheckOptions options;
  bool mutants = false;             // also grade the reference's mutants; a blind spot fails
  std::vector<std::string> scenes;  // only these scenes (verify_task's `only`)
  bool colour = false;
};

struct VerifyTotals {
  std::size_t total = 0, failed = 0;
  std::vector<report::JUnitCase> junit;  // one per row
};

// Verifies each task, printing to `out` as the rows come. A task that cannot be loaded or
// verified (its reference does not build) stops it with the problem.
Result<VerifyTotals> verify(const VerifyRequest& request, std::ostream& out);

struct MutateRequest {
  std::vector<std::string> tasks;  // empty: every task
  runner::MutateOptions options;
  std::string library_dir;  // where the draft library mistakes go; empty: none written
};

struct MutateTotals {
  nlohmann::json tasks = nlohmann::json::array();  // report::mutation_json of each task
  bool blind_spots = false;
};

// Mutates each task's reference, printing a line per mutant and the figures to `out`.
Result<MutateTotals> mutate(const MutateRequest& request, std::ostream& out);

}  // namespace grader::console
