// Which lighting model a reference computes: its full render of every setup against the CPU
// oracle's for each candidate model (and set of judged terms), as verify's oracle check compares
// them. `grader init` picks the model with it; `grader verify` names the [model] key to check
// when the declared model disagrees and a neighbour of it agrees; `check` and `grade` warn when
// the declared model disagrees (declared_model_warning).
#pragma once

#include <string>
#include <vector>

#include "session/session.h"
#include "spec/task.h"

namespace grader::runner {

struct ModelCandidate {
  spec::Model model;
  std::vector<spec::Term> terms;  // the judged lighting terms the oracle sums
};

struct ModelFit {
  ModelCandidate candidate;
  int setups = 0;
  int disagreeing = 0;  // setups whose full render differs beyond the task's tolerance
  double worst = 0;     // the largest share of pixels beyond tolerance
  spec::SetupName worst_setup;
  bool agrees() const { return setups > 0 && disagreeing == 0; }
};

// Every candidate against the session's reference renders, in the candidates' order. A mesh
// that cannot be built is a problem.
Result<std::vector<ModelFit>> fit_models(const spec::Task& task, Session& session,
                                         const std::vector<ModelCandidate>& candidates);

// The model in plain words: "phong highlight, gated, per fragment, attenuated".
std::string describe_model(const spec::Model& model, const std::vector<spec::Term>& terms);

// The declared model with one key changed, for each key that can change: highlight,
// highlight_gated, shading, attenuation, ambient_attenuated, ambient; with the key and its new
// value as the task file spells them ("highlight_gated = false").
struct ModelVariation {
  spec::Model model;
  std::string key_and_value;
};
std::vector<ModelVariation> model_variations(const spec::Task& task);

// When the reference disagrees with the CPU evaluation of the task's own [model] in some setup
// (what `grader verify` fails on), a warning for whoever grades with it: how many setups, the
// worst, and to run verify. Empty when they agree.
Result<std::string> declared_model_warning(const spec::Task& task, Session& session);

}  // namespace grader::runner
