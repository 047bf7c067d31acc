// Diagnosis: which library mistake (tasks/<name>/mistakes/) explains a submission's wrong
// terms. The judge asks for the mistakes' renders through MistakeRenders and never draws them
// itself: whoever owns the engine draws (session/render_store.h), and a test can hand in images.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "core/image.h"
#include "grader/finding.h"
#include "judge/judge.h"
#include "plan/plan.h"
#include "spec/task.h"

namespace grader::judge {

// The renders of the task's library mistakes, drawn on demand.
class MistakeRenders {
 public:
  virtual ~MistakeRenders() = default;
  // \param mistake  an index into task.mistakes
  // \param value    the value of its parameter (spec::MistakeParameter), as GLSL spells it: one of
  //                 its words, or any number (spec::glsl_float); empty: its first value, or none
  // \param setup    an index into the setups the submission's renders are in
  // \param pass     the pass to draw (full, or one term alone)
  // \return the mistake's render, or nullptr when its shaders cannot be read or built. The
  //         image stays valid while at most 4 * setups + 4 further renders are asked for.
  virtual const Image* mistake_render(std::size_t mistake, const std::string& value, std::size_t setup,
                                      const plan::Pass& pass) = 0;
  // A pass of the submission that judging did not draw (plan::close_up_pass), drawn for the
  // diagnosis only; nullptr when it cannot be drawn. Valid until the next call.
  virtual const Image* submission_render(std::size_t setup, const plan::Pass& pass) = 0;
};

// The number that fits a numeric parameter of mistake `m` best: the value in the parameter's range
// whose renders of the mistake's terms are nearest (squared distance) the submission's, in the
// kFitSetups setups where those differ most from the reference's. A grid of kFitGrid values over
// the range (by its logarithm when it is positive and wide) and the listed values, then kFitSteps
// steps of a golden-section search beside the best, then the best rounded to one, two and three
// digits (students write 100 or 57.3); about 30 renders per setup and term. Nothing when the
// mistake has no numeric parameter or cannot be drawn.
inline constexpr std::size_t kFitSetups = 2;
inline constexpr int kFitGrid = 9;
inline constexpr int kFitSteps = 16;
std::optional<std::string> fit_parameter(const spec::Task& task, const std::vector<SetupRenders>& renders,
                                         MistakeRenders& mistakes, std::size_t m);

// For each error finding about a wrong term (its code is the term's: "diffuse.negative"), the
// library mistake whose renders agree with the submission's in every setup, if there is one;
// the finding is then rewritten to name it (explain_with_mistake). Nothing is claimed otherwise.
// A mistake must agree on the render of every term it makes wrong, not only the finding's, and
// may make no term wrong that the submission has right. Among those that agree, the one that
// makes exactly the submission's wrong terms wrong wins, then the closest agreement, then the
// full picture's agreement. A mistake with a parameter is judged at each of its words, or, for a
// number, at the value that fits the submission's renders best (fit_parameter) and at its listed
// values; the best of them stands for the mistake, and the finding names the value. A tie is not
// evidence: when the submission's render of the term is blank (a black render would agree with
// it), every mistake that leaves it dark agrees, so one is named only when its full picture
// confirms it (the only one agreeing within tolerance; else the one agreeing within tolerance in
// three quarters of the setups where no other does in half as many; else the one agreeing on at
// least half the object where the next look-alike agrees on a quarter less); otherwise the
// finding names none and lists them (list_lookalikes).
// \param task         the task, with its mistake library
// \param renders      the submission's renders, one SetupRenders per setup
// \param wrong_terms  the terms the judgement found wrong
// \param mistakes     where the mistakes' renders come from
// \param findings     the findings to explain, rewritten in place
void explain_findings(const spec::Task& task, const std::vector<SetupRenders>& renders,
                      const std::set<spec::Term>& wrong_terms, MistakeRenders& mistakes,
                      std::vector<Finding>& findings);

}  // namespace grader::judge
