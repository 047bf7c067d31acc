// What `grader mutate` prints and writes: a line per mutant, figures per operator, and the
// same as JSON. Plain data in, text out.
#pragma once

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grader/grader.h"

namespace grader::report {

// What became of a mutant (checks/mutate.h says how each is found). timed_out: it ran past the
// time a mutant may take (a loop the change made endless): detected like a killed one (a
// student's shader that does it gets `timeout`), told apart because its time is the limit, not
// its grading.
enum class MutantFate { killed, timed_out, equivalent, below_tolerance, blind_spot, invalid };
// "killed", "timed out", "equivalent", "below tolerance", "blind spot", "invalid".
const char* fate_name(MutantFate fate);

struct MutantRow {
  std::string op;           // the operator's name
  std::string description;  // "fragment line 51: max(nDotL, 0.0) -> nDotL"
  MutantFate fate = MutantFate::invalid;
  Verdict verdict = Verdict::pass;
  std::set<spec::Term> wrong;
  spec::SetupName killer;  // a blind spot's battery setup
  double seconds = 0;
};

// The figures of one task's run besides its mutants: how many battery setups the survivors
// were graded on, and where the time went (seconds): generating the mutants, then each round
// of grading (the task's scenes, the battery, the battery at the tolerance's floor).
struct MutationFigures {
  std::size_t battery_setups = 0;
  double seconds = 0;  // all of it
  double generate = 0, task = 0, battery = 0, strict = 0;
};

// "killed      [diffuse]            fragment line 51: max(nDotL, 0.0) -> nDotL", "\n" last.
std::string mutant_line(const MutantRow& row);

// Per operator and in all: mutants, killed, survived (equivalent, blind spots), invalid; the
// mutation score (killed of the valid mutants that are not equivalent) and the time.
std::string mutation_summary(const std::string& task, const std::vector<MutantRow>& rows,
                             const MutationFigures& figures);

nlohmann::json mutation_json(const std::string& task, const std::vector<MutantRow>& rows,
                             const MutationFigures& figures);

}  // namespace grader::report
