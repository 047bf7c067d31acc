// Term verdicts: from the reference and submission renders of every pass, which lighting
// term is right, which is wrong, where it shows, and why in a student's words.
#pragma once

#include <list>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "grader/finding.h"
#include "judge/compare.h"
#include "plan/plan.h"
#include "spec/task.h"

namespace grader::judge {

struct PassRender {
  PassRender() = default;
  PassRender(PassRender&&) noexcept = default;
  PassRender& operator=(PassRender&&) noexcept = default;
  PassRender(const PassRender&) = default;
  PassRender& operator=(const PassRender&) = default;
  PassRender(plan::Pass pass_, Image reference_, Image submission_, std::vector<float> sensitivity_ = {})
      : pass(std::move(pass_)),
        reference(std::move(reference_)),
        submission(std::move(submission_)),
        sensitivity(std::move(sensitivity_)) {}

  plan::Pass pass;
  Image reference;
  Image submission;
  // Per pixel, how much the reference changes when its inputs are perturbed slightly
  // (plan::perturbations); empty when not measured.
  std::vector<float> sensitivity;

  // What depends on the reference alone, made on first use and kept here: a session judges
  // every submission against the same passes (session/session.cpp), so it is made once per
  // session. The reference and the sensitivity must not change once these have been asked for.
  // The tolerance image (tolerance_image, with the sensitivity or without it).
  const std::vector<float>& tolerance(const spec::Tolerance& tolerance, bool with_sensitivity) const;
  // The reference as compare() reads it (prepare_reference). A base, when given, is always the
  // same image (the setup's dark reference), so it is kept by whether there is one.
  const ReferenceView& view(ValueMode mode, const Image* base) const;

 private:
  struct KeptTolerance {
    float absolute, sensitivity;
    bool with_sensitivity;
    std::vector<float> pixels;
  };
  struct KeptView {
    ValueMode mode;
    bool with_base;
    ReferenceView view;
  };
  // Lists: what was handed out stays where it is when more is kept, and a PassRender moves
  // without copying (a list's move cannot throw, so a vector of passes moves them too).
  mutable std::list<KeptTolerance> kept_tolerances_;
  mutable std::list<KeptView> kept_views_;
};

struct SetupRenders {
  spec::SetupName name;
  std::vector<PassRender> passes;
  const PassRender* find(const std::string& pass_name) const;
};

using Status = TermStatus;

// One term in one setup.
struct TermCheck {
  spec::Term term;
  Status status = Status::untested;
  Comparison comparison;              // the comparison that decided it
  TermFault how = TermFault::wrong;   // how it is wrong, when it is
  std::optional<spec::Term> partner;  // for errors that show only in a pair
  // A term wrong only by a factor (its render matches the reference times this within
  // tolerance): a strength or a constant changed (term_scale).
  std::optional<float> scale;
  // A term wrong by its bias alone (rules.h biased): every pixel near enough, the whole term off
  // one way by this share (-0.05: 5% too dark).
  std::optional<double> bias;
};

struct SetupJudgement {
  spec::SetupName name;
  std::vector<TermCheck> terms;  // lighting terms and geometry
  bool full_ok = true;
  bool uncontrolled_light = false;  // the dark pass is not dark
  Comparison dark;
  Comparison full;                       // the full render, as a viewer sees it
  std::vector<plan::Pass> pairs_wanted;  // render these and judge again
  std::vector<Finding> findings;         // setup-specific, beyond the per-term ones
};

// NaN that shows in the renders of several terms (0 * NaN is NaN) is blamed over every setup
// together, pixel by pixel (docs/judging.md section 4; the rules in judge/nan_blame.h): on the
// terms that overflowed (blame_overflow), and the rest of it by the first of blame_zero_reference,
// blame_clear_majority, blame_leftovers_on_overflow and blame_every_term that names a term.
// One flag per plan::lighting_terms(task).
// `masks`: shared_nan_mask of each setup, when the caller made them (judge_setup reads them too).
std::vector<bool> blame_shared_nan(const spec::Task& task, const std::vector<SetupRenders>& setups,
                                   const std::vector<std::vector<std::uint8_t>>* masks = nullptr);
// Pixels where the renders of two or more isolated terms hold NaN or Inf.
std::vector<std::uint8_t> shared_nan_mask(const spec::Task& task, const SetupRenders& renders);

// Judges one setup: geometry, the dark pass, each term alone, the full picture and the pairs
// (judge/rules.h, docs/judging.md section 8). `nan_blame` (from blame_shared_nan over all
// setups) says which terms the NaN shared between terms is blamed on; without it, this setup
// alone decides.
// `shared`: shared_nan_mask(task, renders), when the caller made it.
SetupJudgement judge_setup(const spec::Task& task, const SetupRenders& renders,
                           const std::vector<bool>* nan_blame = nullptr,
                           const std::vector<std::uint8_t>* shared = nullptr);

struct TermVerdict {
  spec::Term term;
  Status status = Status::untested;
  std::size_t setups_judged = 0;
  std::size_t setups_wrong = 0;
  spec::SetupName worst_setup;  // where it shows most
  double fail_fraction = 0;     // there; for a term that is ok, the largest of any setup
  float worst_excess = 0;
  std::size_t non_finite = 0;        // all setups together
  std::size_t worst_non_finite = 0;  // in worst_setup
  std::optional<PixelReport> pixel;
  spec::Tolerance tolerance;
  TermFault how = TermFault::wrong;  // as in TermCheck, from the worst setup
  std::optional<spec::Term> partner;
  std::optional<float> scale;  // as in TermCheck, from the worst setup
  std::optional<double> bias;  // as in TermCheck, from the worst setup
  // A highlight right with an exponent of the student's ([interface] free): the exponent fitted.
  std::optional<float> exponent;
  // Per setup where it was judged, in setup order: how widely and how far it is off there, for
  // partial credit (report/score.h).
  std::vector<SetupFigures> setups;
};

struct Judgement {
  std::vector<TermVerdict> terms;
  std::vector<Finding> findings;
  bool passed = false;
};

// Over all setups: each term's verdict from its worst setup, less what is explained elsewhere,
// the uncontrolled-light finding and one combined.wrong (judge/rules.h).
Judgement combine(const spec::Task& task, const std::vector<SetupJudgement>& setups);
// Judgement::passed: every term right and no finding an error.
bool passes(const Judgement& judgement);

// The student-facing finding for a wrong term (judge/feedback.cpp).
Finding term_finding(const spec::Task& task, const TermVerdict& verdict);
// The note for a term right with a strength the student picked (TermFault::chosen): the value.
Finding chosen_finding(const spec::Task& task, const TermVerdict& verdict);
// A term's coefficient times its light, in the task's names: "uKa * uLightAmbient".
std::string term_product(const spec::Task& task, spec::Term term);

// Diagnosis: does a library mistake explain the submission's wrong term? `pairs` holds, per
// setup, the submission's render and the mistake's render of the pass that judges the term
// (the isolated pass; the full pass for geometry). Returns the agreement (1 - the largest
// failing fraction) when every setup matches within the term's tolerance.
std::optional<double> mistake_agreement(const spec::Task& task, spec::Term term,
                                        const std::vector<std::pair<const Image*, const Image*>>& pairs);
// How well two full renders agree, as a viewer sees them, over the setups: `mean` is 1 - the
// mean failing fraction (coverage included), which breaks ties between mistakes that isolate the
// same; `matches` says whether every setup agrees within the task's tolerance.
struct PictureAgreement {
  double mean = 0;
  bool matches = false;
  std::size_t setups_matching = 0;  // the setups whose picture agrees within tolerance
};
PictureAgreement picture_agreement(const spec::Task& task,
                                   const std::vector<std::pair<const Image*, const Image*>>& pairs);
// Rewrites a term's finding to name the mistake that explains it, with its parameter at `value`
// (empty without one): "{value}" in its message and hint becomes the value's label.
void explain_with_mistake(const spec::Task& task, Finding& finding, const spec::Mistake& mistake,
                          const std::string& value, double agreement);
// Adds to a term's finding the library mistakes that render it alike, none of which the renders
// can tell apart from the others or confirm: the finding names none of them as the cause.
void list_lookalikes(Finding& finding, const std::vector<const spec::Mistake*>& lookalikes);

}  // namespace grader::judge
