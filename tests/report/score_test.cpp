// The score of a report (report/score.h): a term earns its weight when it is ok and no error names
// it; an error no term is blamed for costs the lightest term, so a failing report never scores
// full marks. Under the partial rule a wrong term earns part of its weight by how widely and how
// far it is off in each setup (docs/judging.md section 9).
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

// Partial credit: a report of ambient (weight 2, right) and diffuse (weight 8, wrong), judged in
// `setups` setups, each right but those `wrong` gives, with the default scale.
SetupFigures right_in(int index) {
  SetupFigures s;
  s.setup = {"scene" + std::to_string(index), "key"};
  return s;
}
SetupFigures wrong_in(int index, double share, double error, bool lost = false) {
  SetupFigures s = right_in(index);
  s.wrong = true;
  s.lost = lost;
  s.share = share;
  s.error = error;
  return s;
}
Report partial_report(std::size_t setups, const std::vector<SetupFigures>& wrong,
                      spec::Credit credit = spec::Credit::partial) {
  Report r = report_of({{TermStatus::ok, 2}, {TermStatus::wrong, 8}});
  r.score_rule.credit = credit;
  for (TermReport& term : r.terms) {
    for (std::size_t i = 0; i < setups; ++i) term.setups.push_back(right_in(static_cast<int>(i)));
    term.setups_judged = setups;
  }
  TermReport& diffuse = r.terms[1];
  for (const SetupFigures& s : wrong) diffuse.setups[std::stoul(s.setup.scene.substr(5))] = s;
  diffuse.setups_wrong = wrong.size();
  r.findings.push_back(error_on(diffuse.term));
  return r;
}

TEST(Score, AllOrNothingGivesAWrongTermNothingHoweverLittleItIsOff) {
  const Report r = partial_report(12, {wrong_in(3, 0.037, 0.1)}, spec::Credit::all_or_nothing);
  EXPECT_EQ(term_credits(r), (std::vector<double>{1, 0}));
  EXPECT_DOUBLE_EQ(score_of(r), 2.0);
}

TEST(Score, ASetupLosesByHowWidelyTimesHowFarEachCappedAtOne) {
  const spec::ScoreRule rule;  // widely 0.25, far 0.5
  EXPECT_DOUBLE_EQ(setup_loss(right_in(0), rule), 0.0);
  EXPECT_DOUBLE_EQ(setup_loss(wrong_in(0, 0.125, 0.25), rule), 0.5 * 0.5);
  EXPECT_DOUBLE_EQ(setup_loss(wrong_in(0, 0.5, 0.25), rule), 1.0 * 0.5);
  EXPECT_DOUBLE_EQ(setup_loss(wrong_in(0, 0.125, 3.0), rule), 0.5 * 1.0);
  // NaN, no light, or a pair's comparison: the figures do not count, the setup is lost.
  EXPECT_DOUBLE_EQ(setup_loss(wrong_in(0, 0.001, 0.001, true), rule), 1.0);
}

TEST(Score, ATermOffOnASmallShareInOneSetupOfManyEarnsCloseToTheMost) {
  // 3.7% of its pixels, 10% too dark, in 1 of 12 setups: it loses 0.0296 there, 0.0025 on the mean.
  Report r = partial_report(12, {wrong_in(5, 0.037, 0.1)});
  r.score_rule.most = 0.999;
  EXPECT_NEAR(term_credits(r)[1], 0.998, 1e-9);
  // The most a wrong term earns caps it, so a failing submission never gets full marks.
  r.score_rule.most = 0.9;
  EXPECT_EQ(term_credits(r), (std::vector<double>{1, 0.9}));
  EXPECT_NEAR(score_of(r), 10.0 * (2 + 8 * 0.9) / 10, 1e-12);
  EXPECT_LT(score_of(r), 10.0);
}

TEST(Score, PartialCreditIsOneLessTheMeanLossOverTheJudgedSetups) {
  // Two setups of four, each losing 0.5 * 0.5: the mean loss is 0.125.
  const Report r = partial_report(4, {wrong_in(0, 0.125, 0.25), wrong_in(2, 0.125, 0.25)});
  EXPECT_DOUBLE_EQ(term_credits(r)[1], 0.875);
  EXPECT_NEAR(score_of(r), 10.0 * (2 + 8 * 0.875) / 10, 1e-12);
}

TEST(Score, NanLosesItsSetupWhateverItsShare) {
  const Report r = partial_report(4, {wrong_in(1, 0.002, 0.0, true)});
  EXPECT_DOUBLE_EQ(term_credits(r)[1], 0.75);
  const Report everywhere = partial_report(2, {wrong_in(0, 0.002, 0.0, true), wrong_in(1, 0.002, 0.0, true)});
  EXPECT_DOUBLE_EQ(term_credits(everywhere)[1], 0.0);
}

TEST(Score, AMissingTermEarnsNothingThoughItIsRightWhereItHasNothingToShow) {
  // Dark in every setup: right in the two where the reference is dark too, lost in the others.
  Report r = partial_report(4, {wrong_in(0, 1.0, 1.0, true), wrong_in(1, 1.0, 1.0, true)});
  for (SetupFigures& s : r.terms[1].setups) s.dark = true;
  EXPECT_DOUBLE_EQ(term_credits(r)[1], 0.0);
  // Lit where it is right: it is there, wrong in half the setups.
  r.terms[1].setups[3].dark = false;
  EXPECT_DOUBLE_EQ(term_credits(r)[1], 0.5);
  // Its finding says missing: nothing.
  r.terms[1].fault = TermFault::missing;
  EXPECT_DOUBLE_EQ(term_credits(r)[1], 0.0);
}

TEST(Score, WhatNoFigureOfTheTermAloneMeasuresEarnsNothingAsToday) {
  const Report base = partial_report(12, {wrong_in(5, 0.037, 0.1)});
  ASSERT_DOUBLE_EQ(term_credits(base)[1], 0.9);
  // Wrong only beside another term: the comparison is the pair's.
  for (TermFault fault : {TermFault::wrong_together, TermFault::hidden_negative}) {
    Report r = base;
    r.terms[1].fault = fault;
    EXPECT_DOUBLE_EQ(term_credits(r)[1], 0.0);
  }
  // Light no uniform controls, blamed on the term: the dark pass's.
  Report uncontrolled = base;
  Finding light = error_on(uncontrolled.terms[1].term);
  light.code = Rule::light_uncontrolled;
  uncontrolled.findings.push_back(light);
  EXPECT_DOUBLE_EQ(term_credits(uncontrolled)[1], 0.0);
  // Untested (the geometry wrong, or grading stopped), and the geometry itself: a gate.
  Report untested = base;
  untested.terms[1].status = TermStatus::untested;
  EXPECT_DOUBLE_EQ(term_credits(untested)[1], 0.0);
  Report geometry = base;
  geometry.terms[1].term = spec::Term::geometry;
  geometry.findings.back().term = spec::Term::geometry;
  EXPECT_DOUBLE_EQ(term_credits(geometry)[1], 0.0);
}

TEST(Score, UnderPartialCreditAnErrorNoTermIsBlamedForStillDocksTheLightestTerm) {
  Report r = partial_report(4, {});
  r.terms[1].status = TermStatus::ok;
  r.findings = {error_on(std::nullopt)};
  EXPECT_EQ(term_credits(r), (std::vector<double>{0, 1}));
  EXPECT_DOUBLE_EQ(score_of(r), 8.0);
}

TEST(Score, TheCreditTextSaysWhatAWrongTermEarnsAndWhy) {
  Report r = partial_report(12, {wrong_in(5, 0.037, 0.1)});
  EXPECT_EQ(credit_text(r, r.terms[1], 0.9),
            "earns 0.90 of its weight: off on 3.7% of its pixels in 1 of 12 setups");
  // 0.016 lost in one setup, everything in two: 1 - 2.016 / 12.
  r = partial_report(12, {wrong_in(2, 0.02, 0.1), wrong_in(5, 0.3, 0.1, true), wrong_in(7, 0.1, 0.1, true)});
  EXPECT_EQ(credit_text(r, r.terms[1], term_credits(r)[1]),
            "earns 0.83 of its weight: off on up to 30.0% of its pixels in 3 of 12 setups, wholly in 2");
  r.terms[1].fault = TermFault::missing;
  EXPECT_EQ(credit_text(r, r.terms[1], 0), "earns none of its weight: no light where it should show");
}

TEST(Score, NoWeightAtAllScoresZero) {
  EXPECT_DOUBLE_EQ(score_of(report_of({})), 0.0);
  EXPECT_DOUBLE_EQ(score_of(report_of({{TermStatus::ok, 0}})), 0.0);
}

}  // namespace
}  // namespace grader::report
