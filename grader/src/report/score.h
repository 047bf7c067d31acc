// The score of a report: which judged terms earn their weight. One rule for the report's own
// score and for the tests of Gradescope's results, so the two always agree.
#pragma once

#include <vector>

#include "grader/grader.h"

namespace grader::report {

// Whether an error finding names `term` (none: an error no term is blamed for).
bool named_by_error(const Report& report, std::optional<spec::Term> term);

// Per entry of report.terms: whether it earns its weight. A term earns it when it is ok and no
// error finding names it. An error that no term can be blamed for (the picture is wrong though
// every term and pair of terms is right) costs the first term of the smallest positive weight,
// so a submission that fails never gets the full score.
std::vector<bool> earned_terms(const Report& report);

// report.max_score times the share of the weight that is earned.
double score_of(const Report& report);

}  // namespace grader::report
