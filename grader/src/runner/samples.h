// The bundled sample submissions: submissions/<task>/<name>/ with an expect.toml that states
// the verdict and the wrong terms the grader must find. They double as tests of its judgment.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "core/problem.h"
#include "grader/grader.h"

namespace grader::runner {

struct Sample {
  std::string task;
  std::string name;
  std::string folder;
  std::string description;
  std::string verdict;          // expected
  std::set<std::string> wrong;  // expected wrong terms
};

// Every sample of every task under `root`, sorted by task and name; a malformed expect.toml
// is a problem naming its file and line.
Result<std::vector<Sample>> find_samples(const std::string& root);

struct SampleOutcome {
  bool matches = false;
  std::string got_verdict;
  std::set<std::string> got_wrong;
};

SampleOutcome compare_with_expectation(const Sample& sample, const Report& report);

// Where the bundled samples are: ./submissions, else the source tree's.
std::string default_samples_root();

}  // namespace grader::runner
