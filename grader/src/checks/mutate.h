// `grader mutate TASK`: mutation testing of a task. Mutants of the reference
// (frontend/mutants.h) are graded like a class (classroom/bulk.h): killed (some term wrong),
// survived (it passes) or invalid (it does not compile or link, or the grader cannot drive it).
// A survivor is graded again on a standard battery of scenes (every light setup of the task on
// a sphere, an ellipsoid, a coarse sphere, a torus and a plane under strong perspective): one
// that fails there is a blind spot of the task's scenes, and the battery's setup that kills
// it is named. One that passes there too is graded on the battery once more with the tolerance
// at its floor (half an 8-bit step, no sensitivity, no failing pixel allowed): passing that, it
// renders as the reference does, equivalent as far as the battery can tell; failing it, its
// difference is real but smaller than the task's tolerance (below tolerance).
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "frontend/mutants.h"
#include "grader/grader.h"
#include "report/mutation_table.h"

namespace grader::runner {

using report::MutantFate;

struct MutantOutcome {
  frontend::Mutant mutant;
  MutantFate fate = MutantFate::invalid;
  Verdict verdict = Verdict::pass;  // on the task's scenes
  std::set<spec::Term> wrong;       // killed: the terms it makes wrong
  spec::SetupName killer;           // blind spot: the battery's setup where it fails first
  std::set<std::string> named;      // killed: the library mistakes its report names
  double seconds = 0;
};

struct MutationRun {
  std::string task;
  std::vector<MutantOutcome> mutants;
  report::MutationFigures figures;  // battery setups, time per round
};

// The standard battery for `task`: its light setups on five standard scenes. `strict`: with
// the tolerance at its floor.
spec::Task battery_task(const spec::Task& task, bool strict = false);

struct MutateOptions {
  CheckOptions check;
  int workers = 0;              // grade's worker processes; 0: the number of cores
  // Per mutant: one that loops costs only itself. A mutant's grading takes well under a second,
  // so a few seconds tell a loop from a slow renderer.
  double timeout_seconds = 8;
};

// Generates and grades every mutant of the task's reference, as `grade` grades a class (in
// parallel worker processes: a mutant that loops or crashes costs only itself); `on_mutant`
// sees each outcome as it is known. A reference that cannot be read or does not build is a
// problem.
Result<MutationRun> mutate_task(const spec::Task& task, const MutateOptions& options,
                                const std::function<void(const MutantOutcome&)>& on_mutant = {});

// For each killed mutant that no library mistake explains, a draft library mistake under
// `dir`: a folder with the mutant's two files and a mistake.toml with the terms the renders
// show wrong, a code to check, and an empty message and hint for the instructor to write
// (the task reader refuses an empty message, so a draft moved into mistakes/ unwritten says
// so at its line). An existing folder is never overwritten. Returns the folders written.
Result<std::vector<std::string>> write_library_drafts(const spec::Task& task, const MutationRun& run,
                                                      const std::string& dir);

}  // namespace grader::runner
