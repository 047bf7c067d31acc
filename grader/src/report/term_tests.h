// The judged terms as the tests of a grading platform (Gradescope, PrairieLearn): each scored
// term's share of the points, whether it earned it, and the findings a student reads under it.
// Plain data in, plain data out; each platform's writer formats it.
#pragma once

#include <string>
#include <vector>

#include "grader/grader.h"

namespace grader::report {

struct TermTest {
  const TermReport* term = nullptr;
  double max_points = 0;  // its share of the task's max_score, in hundredths
  double points = 0;      // max_points times its credit, in hundredths
  double credit = 0;      // the share of its points it earns (report/score.h)
  bool earned = false;    // all of them
  // Right, named by no error, yet not earned: it pays for an error no single term explains.
  bool docked = false;
  std::vector<const Finding*> findings;  // on its term, in the report's order
};

// The scored terms (weight > 0; a gate like geometry scores through the others), in the
// report's order, each earning its share by the grader's own rule (report/score.h). The shares
// are rounded to hundredths and the last takes what rounding left, so they add up to the
// task's max_score exactly.
std::vector<TermTest> term_tests(const Report& report);

// Why a test earned nothing that has no finding of its own ("" when it has, or earned):
// untested because the geometry is wrong or grading stopped, or docked.
std::string unexplained_loss(const Report& report, const TermTest& test);

// For a wrong term under the partial rule, what part of its points it earns and why ("This term
// earns 0.86 of its weight: off on 3.7% of its pixels in 1 of 12 setups."); "" otherwise.
std::string credit_note(const Report& report, const TermTest& test);

// The findings that belong to no test: no term, or a term that scores nothing (geometry).
std::vector<const Finding*> general_findings(const Report& report, const std::vector<TermTest>& tests);

double hundredths(double value);

}  // namespace grader::report
