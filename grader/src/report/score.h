// The score of a report: the share of its weight each judged term earns. One rule for the
// report's own score and for the tests of Gradescope's and PrairieLearn's results, so they
// always agree.
#pragma once

#include <string>
#include <vector>

#include "grader/grader.h"

namespace grader::report {

// Whether an error finding names `term` (none: an error no term is blamed for).
bool named_by_error(const Report& report, std::optional<spec::Term> term);

// What one setup costs a wrong term under the partial rule, 0 to 1: everything where no figure
// measures it (SetupFigures::lost), else min(1, share / widely) * min(1, error / far); nothing
// where the term is right.
double setup_loss(const SetupFigures& setup, const spec::ScoreRule& rule);

// Per entry of report.terms: the share of its weight it earns, 0 to 1, to the thousandth. A term
// earns all of it when it is ok and no error finding names it. A wrong one earns nothing under
// the all_or_nothing rule (the default), and under the partial rule 1 less its mean loss over
// the setups where it was judged, at most `most`, unless it is wrong in a way no figure of it
// alone measures (missing, untested, wrong only beside another term, light no uniform
// controls, geometry: docs/judging.md section 9). An error that no term can be blamed for (the
// picture is wrong though every term and pair of terms is right) costs the first term of the
// smallest positive weight, when every term earns all of its weight, so a submission that
// fails never gets the full score.
std::vector<double> term_credits(const Report& report);
// Per entry of report.terms: whether it earns its whole weight.
std::vector<bool> earned_terms(const Report& report);

// report.max_score times the share of the weight that is earned.
double score_of(const Report& report);

// For a wrong term under the partial rule, what it earns and why, for people: "earns 0.86 of
// its weight: off on 3.7% of its pixels in 1 of 12 setups" ("up to" the widest when it is off
// in several; ", wholly in N" for the setups that lose everything), or why it earns nothing
// ("earns none of its weight: no light where it should show").
std::string credit_text(const Report& report, const TermReport& term, double credit);

}  // namespace grader::report
