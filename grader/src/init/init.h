// `grader init`: a task folder from an instructor's reference shaders. The roles of their
// uniforms and attributes are guessed (init/guess.h); every lighting model the guesses allow
// (space, highlight, gating, shading, attenuation, which terms) is rendered by the CPU oracle
// against the reference's own renders of the standard battery (init/draft.h), and the one that
// agrees is written; then the written task is verified as `grader verify` would.
#pragma once

#include <string>
#include <vector>

#include "checks/verify.h"
#include "grader/grader.h"
#include "init/guess.h"

namespace grader::init {

struct InitRequest {
  std::string vertex, fragment;  // the reference's files
  std::string out_dir;           // empty: a folder named after the task, here
  std::string name;              // empty: the reference's folder's name
  CheckOptions options;
};

// One model the oracle tried, and how far the reference was from it.
struct Candidate {
  std::string label;     // "view space, phong highlight, gated, per fragment"
  int setups = 0;        // rendered
  int disagreeing = 0;   // setups where the full render differs beyond tolerance
  double worst = 0;      // the largest share of pixels beyond tolerance
  std::string worst_setup;
};

struct InitOutcome {
  std::string folder, task_file;
  Guesses guesses;
  std::vector<Candidate> tried;  // best first
  bool agreed = false;           // a model agreed in every setup
  runner::TaskVerification verification;
  bool verified = false;  // the written task passed verify: the oracle and the reference
};

Result<InitOutcome> init_task(const InitRequest& request);

}  // namespace grader::init
