// The score of a report (report/score.h): a term earns its weight when it is ok and no error names
// it; an error no term is blamed for costs the lightest term, so a failing report never scores
// full marks.
#include "report/score.h"

#include <gtest/gtest.h>

namespace grader::report {
namespace {

Report report_of(std::vector<std::pair<TermStatus, double>> terms) {
  Report r;
  r.max_score = 10;
  spec::Term next = spec::Term::ambient;
  for (const auto& [status, weight] : terms) {
    TermReport t;
    t.term = next;
    t.status = status;
    t.weight = weight;
    r.terms.push_back(t);
    next = static_cast<spec::Term>(static_cast<int>(next) + 1);
  }
  return r;
}

Finding error_on(std::optional<spec::Term> term, Severity severity = Severity::error) {
  Finding f;
  f.severity = severity;
  f.term = term;
  return f;
}

TEST(Score, EachOkTermEarnsItsShareOfTheMaximum) {
  Report r = report_of({{TermStatus::ok, 1}, {TermStatus::wrong, 2}, {TermStatus::ok, 3}, {TermStatus::untested, 4}});
  EXPECT_EQ(earned_terms(r), (std::vector<bool>{true, false, true, false}));
  EXPECT_DOUBLE_EQ(score_of(r), 10.0 * 4 / 10);
}

TEST(Score, AnErrorNamingAnOkTermTakesItsWeightAndAWarningDoesNot) {
  Report r = report_of({{TermStatus::ok, 1}, {TermStatus::ok, 1}});
  r.findings.push_back(error_on(r.terms[1].term, Severity::warning));
  EXPECT_DOUBLE_EQ(score_of(r), 10.0);
  r.findings.push_back(error_on(r.terms[1].term));
  EXPECT_TRUE(named_by_error(r, r.terms[1].term));
  EXPECT_FALSE(named_by_error(r, r.terms[0].term));
  EXPECT_EQ(earned_terms(r), (std::vector<bool>{true, false}));
  EXPECT_DOUBLE_EQ(score_of(r), 5.0);
}

TEST(Score, AnErrorNoTermIsBlamedForCostsTheLightestTermWithWeight) {
  Report r = report_of({{TermStatus::ok, 0}, {TermStatus::ok, 3}, {TermStatus::ok, 1}, {TermStatus::ok, 1}});
  r.findings.push_back(error_on(std::nullopt));
  EXPECT_TRUE(named_by_error(r, std::nullopt));
  // The first of the lightest positive weights; the weightless term is not the one docked.
  EXPECT_EQ(earned_terms(r), (std::vector<bool>{true, true, false, true}));
  EXPECT_DOUBLE_EQ(score_of(r), 10.0 * 4 / 5);
  // Once some term is already lost, nothing more is docked.
  r.terms[1].status = TermStatus::wrong;
  EXPECT_EQ(earned_terms(r), (std::vector<bool>{true, false, true, true}));
}

TEST(Score, NoWeightAtAllScoresZero) {
  EXPECT_DOUBLE_EQ(score_of(report_of({})), 0.0);
  EXPECT_DOUBLE_EQ(score_of(report_of({{TermStatus::ok, 0}})), 0.0);
}

}  // namespace
}  // namespace grader::report
