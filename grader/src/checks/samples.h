// The bundled sample submissions: submissions/<task>/<name>/ with an expect.toml that states
// the verdict and the wrong terms the grader must find. They double as tests of its judgment.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "grader/grader.h"
#include "grader/problem.h"

namespace grader::runner {

struct Sample {
  std::string task;
  std::string name;
  std::string folder;
  std::string description;
  Verdict verdict = Verdict::pass;  // expected
  std::set<spec::Term> wrong;       // expected wrong terms
  // The codes of the report's error findings ("diffuse.not_clamped": the library mistake it
  // must name), when expect.toml gives them.
  std::optional<std::set<std::string>> codes;
};

// Every sample of every task under `root`, sorted by task and name; a malformed expect.toml
// is a problem naming its file and line.
Result<std::vector<Sample>> find_samples(const std::string& root);

struct SampleOutcome {
  bool matches = false;
  Verdict got_verdict = Verdict::pass;
  std::set<spec::Term> got_wrong;
  std::set<std::string> got_codes;  // of the error findings
};

SampleOutcome compare_with_expectation(const Sample& sample, const Report& report);
// The terms a report has wrong.
std::set<spec::Term> wrong_terms(const Report& report);

// Where the bundled samples are: ./submissions, else the source tree's.
std::string default_samples_root();

}  // namespace grader::runner
