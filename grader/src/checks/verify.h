// `grader verify`: CI for the tasks. The reference passes its own task; every sample
// submission gets the verdict and the wrong terms it is labelled with; every library mistake is
// detected (exactly its terms wrong) and named in the report; and which scenes detect which
// mistake, so a scene that adds nothing is reported as redundant (a hard-case scene, there for
// numeric stability, detects nothing by design).
#pragma once

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "checks/samples.h"
#include "grader/grader.h"

namespace grader::runner {

struct VerifyRow {
  Sample sample;  // for the reference check: name "(reference)", verdict "pass"
  SampleOutcome outcome;
  double seconds = 0;
  // Over the judged terms: how close the submission came to failing (for `grader bench`).
  float worst_excess = 0;          // largest excess of a pixel beyond tolerance
  double worst_fail_fraction = 0;  // largest share of pixels beyond tolerance
};

struct MistakeRow {
  spec::Mistake mistake;
  std::string value;  // its parameter's value, graded as the mistake; empty without a parameter
  Verdict got_verdict = Verdict::pass;
  std::set<spec::Term> got_wrong;
  bool detected = false;                     // verdict fail with exactly the mistake's terms wrong
  bool named = false;                        // a finding carries the mistake's code
  std::vector<spec::SetupName> detected_by;  // the setups where one of its terms is wrong
  double seconds = 0;
  // How plainly it shows: the smallest, over its terms, of the share of pixels beyond tolerance
  // in the setup where the term shows most (wrong needs more than max_fail_fraction).
  double weakest_fail_fraction = 0;
  // Verified on some of the task's scenes only (verify_task's `only`): a mistake that they do
  // not show may pass there, and one they show may be named after a look-alike, but it is
  // never blamed on a term it does not make wrong.
  bool scoped = false;
  bool ok() const;
};

// The CPU oracle against the reference render, for one pass of one setup.
struct OracleRow {
  spec::SetupName setup;
  std::string pass;
  double fail_fraction = 0;
  float worst_excess = 0;
  std::size_t non_finite = 0;
  double coverage_mismatch = 0;
  bool ok = false;
  // When the coverage is why it fails: what to change, in words (the scene, its mesh, its size
  // on screen); empty otherwise.
  std::string coverage_advice;
};

// How the diagnosis did over the failing samples and library mistakes: how many failed, for how
// many some library mistake was named, and of the names, how many the label states (a library
// mistake's own code; a sample's `codes`) and how many no label speaks of (a sample without
// `codes`). Precision is right / (names - unlabelled).
struct DiagnosisFigures {
  std::size_t failing = 0;
  std::size_t named = 0;
  std::size_t names = 0;
  std::size_t right = 0;
  std::size_t unlabelled = 0;
};

// A student's variation of a library mistake with a numeric parameter: the mistake at a value
// verify generates (variation_values), graded as a submission. Recall is how many are named.
struct VariationRow {
  spec::Mistake mistake;
  std::string value;  // as GLSL spells it
  Verdict got_verdict = Verdict::pass;
  std::set<spec::Term> got_wrong;
  bool named = false;  // a finding carries the mistake's code
  std::string named_value;  // the value the finding names
};
// The values a numeric parameter is varied to: a quarter, half and three quarters of its range
// (by its logarithm when the range is positive and wide, as fit_parameter searches it).
std::vector<std::string> variation_values(const spec::MistakeParameter& parameter);

// A term-scaling mutant: the reference with one lighting term scaled by `factor`
// (plan::pass_state), graded as a submission. Caught when that term is wrong; a mutant that
// makes another term wrong is a fault of the judging and fails verify.
struct ScalingRow {
  spec::Term term = spec::Term::diffuse;
  float factor = 1.0f;
  bool caught = false;
  std::set<spec::Term> others_wrong;  // wrong terms besides `term`
  bool ok() const { return others_wrong.empty(); }
};
// The factors verify scales each term by, mildest first.
inline constexpr float kScalingFactors[] = {0.95f, 0.9f, 0.75f, 0.5f};

struct TaskVerification {
  std::string task;
  DiagnosisFigures diagnosis;
  std::string renderer;
  std::vector<VerifyRow> rows;
  std::vector<MistakeRow> mistakes;
  std::vector<spec::SetupName> setups;          // every scene/light of the task
  std::vector<std::string> redundant;           // scenes that detect no mistake no other scene detects
  std::vector<std::string> droppable_together;  // redundant scenes that could all go at once
  std::vector<OracleRow> oracle;                // empty when the oracle does not know the task
  // When the reference disagrees with the oracle, the likely causes the shaders show, in words:
  // a uniform the reference reads that the task never sets, normals turned by the model-view
  // matrix in a scene that scales unevenly.
  std::vector<std::string> oracle_hints;
  std::vector<ScalingRow> scaling;              // per lighting term, per kScalingFactors
  std::vector<VariationRow> variations;         // per mistake with a numeric parameter, variation_values
  // What verify says without failing: declared uniforms the reference never reads and the model
  // does not need.
  std::vector<std::string> warnings;
  bool ok() const;
};

struct VerifyCallbacks {
  std::function<void(const VerifyRow&)> on_row;
  std::function<void(const MistakeRow&)> on_mistake;
  std::function<void(const OracleRow&)> on_oracle;
  std::function<void(const ScalingRow&)> on_scaling;
};

// Verifies one task against the samples under `samples_root`. A task whose reference does not
// build is an error. With `only` (spec::only_scenes names: "tiny-far", "sphere/behind"),
// only those are rendered, so a slow renderer can verify the hard cases alone: every correct
// formulation must pass them, and a mistake or a failing sample must be blamed on none but its
// own terms, but may pass (and may be named after a look-alike mistake).
Result<TaskVerification> verify_task(const spec::Task& task, const std::vector<Sample>& samples,
                                     const CheckOptions& options, const VerifyCallbacks& callbacks,
                                     const std::vector<std::string>& only = {});

}  // namespace grader::runner
