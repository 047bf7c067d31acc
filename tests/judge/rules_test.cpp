// Tests for the judging rules one at a time (judge/rules.h, judge/nan_blame.h), on renders of a
// few pixels built by hand and on evidence counted by hand.
#include "judge/rules.h"

#include <limits>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "judge/judge.h"
#include "judge/nan_blame.h"
#include "plan/plan.h"
#include "spec/task.h"

namespace grader::judge {
namespace {

using spec::Term;

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// Ambient, diffuse and specular, default tolerances; lighting_terms keeps this order.
spec::Task three_terms() {
  spec::Task task;
  task.name = "rules";
  for (Term term : {Term::ambient, Term::diffuse, Term::specular})
    task.terms.push_back({term, 1.0, task.tolerance});
  return task;
}

// A row of pixels, each grey at its value; nullopt leaves the pixel uncovered.
Image row(const std::vector<std::optional<float>>& values) {
  Image image(static_cast<int>(values.size()), 1);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) continue;
    image.covered[i] = 1;
    for (std::size_t c = 0; c < 3; ++c) image.rgba[i * 4 + c] = *values[i];
    image.rgba[i * 4 + 3] = 1.0f;
  }
  return image;
}

// One setup of the isolated passes of ambient, diffuse and specular, each given as its
// reference row and its submission row.
SetupRenders isolated_renders(const std::vector<std::vector<std::optional<float>>>& references,
                              const std::vector<std::vector<std::optional<float>>>& submissions) {
  SetupRenders renders;
  renders.name = {"row", "key"};
  const Term terms[] = {Term::ambient, Term::diffuse, Term::specular};
  for (std::size_t t = 0; t < 3; ++t)
    renders.passes.push_back({plan::isolated_pass(terms[t]), row(references[t]), row(submissions[t]), {}});
  return renders;
}

NanEvidence evidence_of(std::size_t nan, std::size_t ambiguous, std::vector<std::size_t> zero,
                        std::vector<std::size_t> alone) {
  NanEvidence evidence(zero.size());
  evidence.shared = evidence.nan = nan;
  evidence.ambiguous = ambiguous;
  evidence.zero = std::move(zero);
  evidence.alone = std::move(alone);
  return evidence;
}

// A term is wrong where it lives: a small region beyond tolerance counts, a speck does not.
TEST(Rules, ASmallRegionFailsWhereTheTermLivesAndASpeckDoesNot) {
  spec::Tolerance t;
  t.max_fail_fraction = 0.01f;
  Comparison c;
  c.compared = 10000;
  EXPECT_FALSE(fails(c, t));
  c.failed = 101;  // more than 1% of the object
  EXPECT_TRUE(fails(c, t));
  // 40 of a 200-pixel highlight: 0.4% of the object, 20% of where the term shows.
  c.failed = 40;
  c.support = 200;
  c.failed_in_support = 40;
  EXPECT_TRUE(fails(c, t));
  // Under 1% of the support, or fewer than kMinFailingPixels: not enough.
  c.support = 5000;
  EXPECT_FALSE(fails(c, t));
  c.support = 100;
  c.failed = c.failed_in_support = kMinFailingPixels - 1;
  EXPECT_FALSE(fails(c, t));
  // A patch of kMinFailingPixels far beyond tolerance counts on its own.
  c.largest_far_cluster = kMinFailingPixels;
  EXPECT_TRUE(fails(c, t));
  c.largest_far_cluster = kMinFailingPixels - 1;
  EXPECT_FALSE(fails(c, t));
  c.non_finite = 1;  // one NaN is always wrong
  EXPECT_TRUE(fails(c, t));
}

TEST(NanEvidence, CountsOverflowZeroAloneAndAmbiguousPixels) {
  const spec::Task task = three_terms();
  // Pixel 0: NaN in all three, diffuse and specular dark there (ambiguous).
  // Pixel 1: NaN in all three, only the specular dark (alone).
  // Pixel 2: Inf in the specular render, NaN (0 * Inf) in the others: an overflow.
  // Pixel 3: NaN in the ambient render only: not shared.
  // Pixel 4: NaN in ambient and diffuse where no reference covers it: every term counts as zero.
  const SetupRenders renders = isolated_renders(
      {{0.1f, 0.1f, 0.1f, 0.1f, std::nullopt},
       {0.0f, 0.5f, 0.5f, 0.5f, std::nullopt},
       {0.0f, 0.0f, 0.3f, 0.3f, std::nullopt}},
      {{kNan, kNan, kNan, kNan, kNan}, {kNan, kNan, kNan, 0.5f, kNan}, {kNan, kNan, kInf, 0.3f, 0.0f}});
  const NanEvidence e = count_shared_nan(task, {renders});
  EXPECT_EQ(e.shared, 4u);
  EXPECT_EQ(e.overflow, 1u);
  EXPECT_EQ(e.nan, 3u);
  EXPECT_EQ(e.ambiguous, 2u);
  EXPECT_EQ(e.infinite, (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(e.zero, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(e.alone, (std::vector<std::size_t>{0, 0, 1}));
  // Counted over setups together: the same setup twice counts twice.
  const NanEvidence twice = count_shared_nan(task, {renders, renders});
  EXPECT_EQ(twice.shared, 8u);
  EXPECT_EQ(twice.zero, (std::vector<std::size_t>{2, 4, 6}));
  // Applied in order: the specular overflowed, and its reference is zero on all the NaN.
  EXPECT_EQ(blame_shared_nan(task, {renders}), (std::vector<bool>{false, false, true}));
}

TEST(NanRules, OverflowNeedsInfOnFivePercentOfTheOverflowPixels) {
  NanEvidence e(3);
  e.shared = e.overflow = 40;
  e.infinite = {1, 2, 38};
  EXPECT_EQ(blame_overflow(e), (std::vector<bool>{false, true, true}));  // 2 of 40 is 5%
}

TEST(NanRules, ZeroReferenceBlamesEveryTermZeroOnNinetyFivePercent) {
  EXPECT_EQ(blame_zero_reference(evidence_of(100, 0, {95, 94, 100}, {0, 0, 0})),
            (std::vector<bool>{true, false, true}));
  // 18 of 19 is 94.7%: not enough.
  EXPECT_EQ(blame_zero_reference(evidence_of(19, 0, {18, 0, 0}, {18, 0, 0})),
            (std::vector<bool>{false, false, false}));
}

TEST(NanRules, ZeroReferenceOnSmallRenders) {
  // NaN shared by all three renders on four pixels; the specular reference is dark on all four,
  // diffuse on three. 95% of four is all four: specular alone is blamed.
  const spec::Task task = three_terms();
  const SetupRenders renders =
      isolated_renders({{0.1f, 0.1f, 0.1f, 0.1f}, {0.0f, 0.0f, 0.0f, 0.6f}, {0.0f, 0.0f, 0.0f, 0.0f}},
                       {{kNan, kNan, kNan, kNan}, {kNan, kNan, kNan, kNan}, {kNan, kNan, kNan, kNan}});
  const NanEvidence e = count_shared_nan(task, {renders});
  EXPECT_EQ(blame_zero_reference(e), (std::vector<bool>{false, false, true}));
  EXPECT_EQ(blame_shared_nan(task, {renders}), (std::vector<bool>{false, false, true}));
}

TEST(NanRules, ClearMajorityPicksTheTermWhoseReferenceAloneIsZeroOnMostPixels) {
  // Diffuse alone is zero on 7 of 10, ambient on 1: over half, and over four times any other.
  EXPECT_EQ(blame_clear_majority(evidence_of(10, 0, {1, 7, 0}, {1, 7, 0})),
            (std::vector<bool>{false, true, false}));
  // Ambient on 2: 4 x 2 is more than 7, no clear majority.
  EXPECT_EQ(blame_clear_majority(evidence_of(10, 0, {2, 7, 0}, {2, 7, 0})),
            (std::vector<bool>{false, false, false}));
  // 7 of 20 is no majority, unless the 8 pixels where two terms are zero are left out: they tell
  // nothing.
  EXPECT_EQ(blame_clear_majority(evidence_of(20, 0, {1, 7, 0}, {1, 7, 0})),
            (std::vector<bool>{false, false, false}));
  EXPECT_EQ(blame_clear_majority(evidence_of(20, 8, {9, 15, 8}, {1, 7, 0})),
            (std::vector<bool>{false, true, false}));
}

TEST(NanRules, ClearMajorityOnSmallRenders) {
  // Five NaN pixels shared by all three renders: the specular reference alone is dark on four,
  // the diffuse alone on one. No term is dark on 95%, so the majority decides.
  const spec::Task task = three_terms();
  const SetupRenders renders = isolated_renders(
      {{0.1f, 0.1f, 0.1f, 0.1f, 0.1f}, {0.5f, 0.5f, 0.5f, 0.5f, 0.0f}, {0.0f, 0.0f, 0.0f, 0.0f, 0.4f}},
      {{kNan, kNan, kNan, kNan, kNan}, {kNan, kNan, kNan, kNan, kNan}, {kNan, kNan, kNan, kNan, kNan}});
  const NanEvidence e = count_shared_nan(task, {renders});
  EXPECT_EQ(e.alone, (std::vector<std::size_t>{0, 1, 4}));
  EXPECT_EQ(blame_zero_reference(e), (std::vector<bool>{false, false, false}));
  EXPECT_EQ(blame_clear_majority(e), (std::vector<bool>{false, false, true}));
  EXPECT_EQ(blame_shared_nan(task, {renders}), (std::vector<bool>{false, false, true}));
}

TEST(NanRules, WhatNoRuleNamesIsTheOverflowsElseEveryTerms) {
  EXPECT_EQ(blame_leftovers_on_overflow({false, true, false}), (std::vector<bool>{false, true, false}));
  EXPECT_EQ(blame_every_term(3), (std::vector<bool>{true, true, true}));
  // All lit where the NaN is: rules 2 and 3 name nothing, and with no overflow every term is blamed.
  const spec::Task task = three_terms();
  const SetupRenders renders = isolated_renders({{0.1f, 0.1f}, {0.5f, 0.5f}, {0.4f, 0.4f}},
                                                {{kNan, kNan}, {kNan, kNan}, {kNan, kNan}});
  EXPECT_EQ(blame_shared_nan(task, {renders}), (std::vector<bool>{true, true, true}));
}

TEST(PairRule, ATermHidesANegativeWhereItsReferenceIsZeroAndItsPartnersIsNot) {
  const float floor = 3.0f / 255.0f;
  const Image dark_left = row({0.0f, 0.0f, 0.5f, 0.5f});
  const Image lit = row({0.1f, 0.1f, 0.1f, 0.1f});
  const std::vector<std::uint8_t> left = {1, 1, 0, 0}, right = {0, 0, 1, 1}, one_left = {1, 0, 1, 1};
  EXPECT_TRUE(hides_negative(dark_left, lit, left, floor));
  EXPECT_FALSE(hides_negative(lit, dark_left, left, floor));
  EXPECT_FALSE(hides_negative(dark_left, lit, right, floor));
  EXPECT_FALSE(hides_negative(dark_left, lit, one_left, floor)) << "a third of the failing pixels";
  EXPECT_FALSE(hides_negative(dark_left, dark_left, left, floor)) << "both zero: neither hides it";
}

TEST(PairRule, NeitherHidingTheErrorBlamesBothTogether) {
  spec::Task task = three_terms();
  task.terms.pop_back();  // ambient and diffuse
  SetupRenders renders;
  renders.name = {"row", "key"};
  const Image ambient = row({0.1f, 0.1f, 0.1f}), diffuse = row({0.5f, 0.5f, 0.5f});
  renders.passes.push_back({plan::isolated_pass(Term::ambient), ambient, ambient, {}});
  renders.passes.push_back({plan::isolated_pass(Term::diffuse), diffuse, diffuse, {}});
  std::vector<TermCheck> checks = {{Term::ambient, Status::ok, {}, TermFault::wrong, {}, {}, {}},
                                   {Term::diffuse, Status::ok, {}, TermFault::wrong, {}, {}, {}}};
  std::vector<plan::Pass> wanted;
  EXPECT_FALSE(blame_hidden_terms_with_pairs(task, renders, nullptr, checks, wanted));
  ASSERT_EQ(wanted.size(), 1u);
  EXPECT_EQ(wanted[0].name, "ambient+diffuse");
  // The pair rendered, too bright everywhere: both terms are lit there.
  renders.passes.push_back(
      {plan::pair_pass(Term::ambient, Term::diffuse), row({0.6f, 0.6f, 0.6f}), row({0.9f, 0.9f, 0.9f}), {}});
  wanted.clear();
  EXPECT_TRUE(blame_hidden_terms_with_pairs(task, renders, nullptr, checks, wanted));
  EXPECT_TRUE(wanted.empty());
  for (const auto& [term, partner] :
       {std::pair{Term::ambient, Term::diffuse}, std::pair{Term::diffuse, Term::ambient}}) {
    const TermCheck& check = term == Term::ambient ? checks[0] : checks[1];
    EXPECT_EQ(check.status, Status::wrong);
    EXPECT_EQ(check.how, TermFault::wrong_together);
    ASSERT_TRUE(check.partner.has_value());
    EXPECT_EQ(*check.partner, partner);
    EXPECT_EQ(check.comparison.failed, 3u);
  }
}

TEST(TermRule, AWrongTermIsClassifiedInOrder) {
  const float floor = 3.0f / 255.0f;
  Comparison wrong;
  wrong.compared = wrong.failed = 2;
  const Image lit = row({0.4f, 0.2f}), black = row({0.0f, 0.0f});
  EXPECT_EQ(classify_wrong_term(wrong, lit, black, floor), TermFault::missing);
  EXPECT_EQ(classify_wrong_term(wrong, black, lit, floor), TermFault::unexpected);
  EXPECT_EQ(classify_wrong_term(wrong, lit, row({0.4f, -0.1f}), floor), TermFault::negative);
  EXPECT_EQ(classify_wrong_term(wrong, lit, row({0.1f, 0.1f}), floor), TermFault::wrong);
  wrong.non_finite = 1;
  EXPECT_EQ(classify_wrong_term(wrong, lit, row({0.4f, -0.1f}), floor), TermFault::nan);
}

SetupJudgement setup_of(const std::string& scene, std::vector<TermCheck> checks) {
  SetupJudgement setup;
  setup.name = {scene, "key"};
  setup.terms = std::move(checks);
  return setup;
}

TermCheck check_with(Term term, Status status, TermFault how, std::optional<Term> partner,
                     std::size_t failed) {
  TermCheck c{term, status, {}, how, partner, {}, {}};
  c.comparison.compared = 100;
  c.comparison.failed = failed;
  return c;
}

// "Missing" is said only when the term is dark wherever it should show: dark in the worst setup
// but lit in another, it is wrong.
TEST(CombineRules, ATermDarkInOneSetupButLitInAnotherIsWrongNotMissing) {
  TermCheck dark = check_with(Term::diffuse, Status::wrong, TermFault::missing, std::nullopt, 90);
  dark.comparison.support = 90;
  TermCheck lit = check_with(Term::diffuse, Status::wrong, TermFault::wrong, std::nullopt, 20);
  lit.comparison.support = 80;
  const spec::Task task = three_terms();
  const std::vector<SetupJudgement> both = {setup_of("a", {dark}), setup_of("b", {lit})};
  const TermVerdict diffuse = judge_term_over_setups(task.terms[1], both, terms_wrong_alone(both));
  EXPECT_EQ(spec::setup_label(diffuse.worst_setup), "a/key");
  EXPECT_EQ(diffuse.how, TermFault::wrong);
  // Right where it shows (ok in b) counts as lit too.
  lit.status = Status::ok;
  const std::vector<SetupJudgement> right = {setup_of("a", {dark}), setup_of("b", {lit})};
  EXPECT_EQ(judge_term_over_setups(task.terms[1], right, terms_wrong_alone(right)).how, TermFault::wrong);
  // Dark in every setup where the reference shows it, or ok only where the reference is black:
  // missing.
  lit.comparison.support = 0;
  const std::vector<SetupJudgement> dark_only = {setup_of("a", {dark}), setup_of("b", {lit})};
  EXPECT_EQ(judge_term_over_setups(task.terms[1], dark_only, terms_wrong_alone(dark_only)).how,
            TermFault::missing);
}

// For partial credit, each setup where a term was judged gives its figures: the failing pixels
// over its support (over the compared pixels without one), their mean relative error, and
// whether no figure measures it there (NaN, missing, a pair); right where it is explained by a
// partner wrong alone elsewhere.
TEST(CombineRules, EachJudgedSetupGivesHowWidelyAndHowFarTheTermIsOff) {
  TermCheck highlight = check_with(Term::specular, Status::wrong, TermFault::wrong, std::nullopt, 6);
  highlight.comparison.support = 24;
  highlight.comparison.relative_error = 1.5;  // over six pixels: 0.25 each
  highlight.comparison.submission_shows = true;
  TermCheck unexpected = check_with(Term::specular, Status::wrong, TermFault::unexpected, std::nullopt, 40);
  unexpected.comparison.relative_error = 80;
  unexpected.comparison.submission_shows = true;
  TermCheck nan = check_with(Term::specular, Status::wrong, TermFault::nan, std::nullopt, 10);
  nan.comparison.non_finite = 4;
  nan.comparison.relative_error = 3;  // over the six finite ones
  TermCheck together = check_with(Term::specular, Status::wrong, TermFault::wrong_together, Term::diffuse, 5);
  TermCheck explained = together;
  TermCheck right = check_with(Term::specular, Status::ok, TermFault::wrong, std::nullopt, 0);
  const std::vector<SetupJudgement> setups = {setup_of("a", {highlight}), setup_of("b", {unexpected}),
                                              setup_of("c", {nan}), setup_of("d", {together}),
                                              setup_of("e", {right})};
  const spec::Task task = three_terms();
  const TermVerdict v = judge_term_over_setups(task.terms[2], setups, terms_wrong_alone(setups));
  ASSERT_EQ(v.setups.size(), 5u);
  EXPECT_EQ(spec::setup_label(v.setups[0].setup), "a/key");
  EXPECT_TRUE(v.setups[0].wrong);
  EXPECT_FALSE(v.setups[0].lost);
  EXPECT_DOUBLE_EQ(v.setups[0].share, 0.25);
  EXPECT_DOUBLE_EQ(v.setups[0].error, 0.25);
  EXPECT_FALSE(v.setups[0].dark);
  EXPECT_DOUBLE_EQ(v.setups[1].share, 0.4);  // no support: of the compared pixels
  EXPECT_DOUBLE_EQ(v.setups[1].error, 2.0);
  EXPECT_TRUE(v.setups[2].lost);
  EXPECT_DOUBLE_EQ(v.setups[2].error, 0.5);
  EXPECT_TRUE(v.setups[3].lost);
  EXPECT_FALSE(v.setups[4].wrong);
  EXPECT_TRUE(v.setups[4].dark);
  // Wrong only together with diffuse, which is wrong alone elsewhere: right there.
  TermCheck diffuse_alone = check_with(Term::diffuse, Status::wrong, TermFault::wrong, std::nullopt, 30);
  const std::vector<SetupJudgement> cleared = {setup_of("a", {explained}), setup_of("b", {diffuse_alone})};
  const TermVerdict w = judge_term_over_setups(task.terms[2], cleared, terms_wrong_alone(cleared));
  ASSERT_EQ(w.setups.size(), 1u);
  EXPECT_FALSE(w.setups[0].wrong);
}

TEST(CombineRules, WrongTogetherIsExplainedByAPartnerWrongAloneElsewhere) {
  const std::vector<SetupJudgement> setups = {
      setup_of("a", {check_with(Term::ambient, Status::wrong, TermFault::wrong_together, Term::diffuse, 5),
                     check_with(Term::diffuse, Status::wrong, TermFault::wrong_together, Term::ambient, 5)}),
      setup_of("b", {check_with(Term::ambient, Status::ok, TermFault::wrong, std::nullopt, 0),
                     check_with(Term::diffuse, Status::wrong, TermFault::wrong, std::nullopt, 30)})};
  const std::set<Term> wrong_alone = terms_wrong_alone(setups);
  EXPECT_EQ(wrong_alone, (std::set<Term>{Term::diffuse}));
  EXPECT_TRUE(explained_elsewhere(setups[0].terms[0], wrong_alone));
  EXPECT_FALSE(explained_elsewhere(setups[0].terms[1], wrong_alone)) << "diffuse is wrong alone itself";

  const spec::Task task = three_terms();
  const TermVerdict ambient = judge_term_over_setups(task.terms[0], setups, wrong_alone);
  EXPECT_EQ(ambient.status, Status::ok);
  EXPECT_EQ(ambient.setups_judged, 2u);
  EXPECT_EQ(ambient.setups_wrong, 0u);
  const TermVerdict diffuse = judge_term_over_setups(task.terms[1], setups, wrong_alone);
  EXPECT_EQ(diffuse.status, Status::wrong);
  EXPECT_EQ(diffuse.setups_wrong, 2u);
  EXPECT_EQ(spec::setup_label(diffuse.worst_setup), "b/key");  // 30% there, 5% in a/key
  EXPECT_EQ(diffuse.how, TermFault::wrong);
  EXPECT_DOUBLE_EQ(diffuse.fail_fraction, 0.3);
  const TermVerdict specular = judge_term_over_setups(task.terms[2], setups, wrong_alone);
  EXPECT_EQ(specular.status, Status::untested);
}

TEST(CombineRules, UncontrolledLightWithoutEmissionOrAmbientBlamesTheFirstTermJudged) {
  spec::Task task = three_terms();
  task.terms.erase(task.terms.begin());  // diffuse and specular
  SetupJudgement lit = setup_of("b", {});
  lit.uncontrolled_light = true;
  lit.dark.worst = PixelReport{3, 4, {0.0f, 0.0f, 0.0f}, {0.2f, 0.2f, 0.2f}, 0.2f, 0.01f};
  SetupJudgement also = lit;
  also.name = {"c", "key"};
  const std::vector<SetupJudgement> setups = {setup_of("a", {}), lit, also};
  std::vector<TermVerdict> verdicts(2);
  verdicts[0].term = Term::diffuse;
  verdicts[0].status = Status::ok;
  verdicts[1].term = Term::specular;
  verdicts[1].status = Status::ok;
  const std::optional<Finding> f = blame_uncontrolled_light(task, setups, verdicts);
  ASSERT_TRUE(f.has_value());
  EXPECT_EQ(f->code, FindingCode{Rule::light_uncontrolled});
  EXPECT_EQ(f->term, spec::Term::diffuse);
  EXPECT_EQ(spec::setup_label(f->scene), "b/key");  // the first setup that shows it
  ASSERT_TRUE(f->pixel.has_value());
  EXPECT_EQ((*f->pixel)[0], 3);
  EXPECT_EQ(verdicts[0].status, Status::wrong);
  EXPECT_EQ(verdicts[1].status, Status::ok);
  EXPECT_FALSE(blame_uncontrolled_light(task, {setup_of("a", {})}, verdicts).has_value());
}

TEST(CombineRules, CombinedWrongIsAddedOnce) {
  std::vector<SetupJudgement> setups = {setup_of("a", {}), setup_of("b", {})};
  setups[0].findings.push_back(combined_wrong(spec::SetupName{"a", "key"}));
  setups[1].findings.push_back(combined_wrong(spec::SetupName{"b", "key"}));
  std::vector<Finding> findings;
  add_setup_findings(setups, findings);
  ASSERT_EQ(findings.size(), 1u);
  EXPECT_EQ(spec::setup_label(findings[0].scene), "a/key");
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

// The lecture's style: one light colour, strengths for ambient and specular, none for diffuse,
// which no uniform switches off (spec::unswitched_term).
spec::Task lecture_terms() {
  spec::Task task = three_terms();
  task.interface.uniforms = {{spec::Role::ka, 0, "uAmbientStrength", {}},
                             {spec::Role::ks, 0, "uSpecularStrength", {}},
                             {spec::Role::light_colour, 0, "uLightColor", {}}};
  task.interface.constants = {spec::Role::kd};
  return task;
}

std::vector<std::optional<float>> ramp(std::size_t n, float from, float to) {
  std::vector<std::optional<float>> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(from + (to - from) * static_cast<float>(i) / static_cast<float>(n - 1));
  return out;
}

std::vector<std::optional<float>> plus(std::vector<std::optional<float>> a, const std::vector<std::optional<float>>& b,
                                       float times = 1.0f) {
  for (std::size_t i = 0; i < a.size(); ++i) *a[i] += times * *b[i];
  return a;
}

std::vector<TermCheck> checks_of(const spec::Task& task, const SetupRenders& renders) {
  std::vector<TermCheck> checks;
  for (Term term : plan::lighting_terms(task))
    checks.push_back(judge_term(task, term, *renders.find(spec::term_name(term)), nullptr, nullptr));
  return checks;
}

// A strength held in the shader (ambient = 0.1 * uLightColor) keeps its term on when its uniform
// is zero: it shows in the diffuse render, and its own render (less the diffuse one) is dark. The
// rule clears diffuse and blames ambient.
TEST(Rules, ATermHeldInTheShaderIsFoundInTheUnswitchedTermsRender) {
  const spec::Task task = lecture_terms();
  ASSERT_EQ(spec::unswitched_term(task), Term::diffuse);
  const auto ambient = ramp(40, 0.1f, 0.1f), diffuse = ramp(40, 0.0f, 0.8f), specular = ramp(40, 0.0f, 0.0f);
  SetupRenders renders = isolated_renders({ambient, diffuse, specular},
                                          {ramp(40, 0.0f, 0.0f), plus(diffuse, ambient), specular});
  std::vector<TermCheck> checks = checks_of(task, renders);
  ASSERT_EQ(checks[0].status, Status::wrong);  // ambient: dark
  ASSERT_EQ(checks[1].status, Status::wrong);  // diffuse: the ambient on top
  EXPECT_TRUE(blame_unswitched_leaks(task, renders, nullptr, checks));
  EXPECT_EQ(checks[1].status, Status::ok);
  EXPECT_EQ(checks[0].status, Status::wrong);
  EXPECT_EQ(checks[0].how, TermFault::not_switched);
  EXPECT_EQ(checks[0].partner, Term::diffuse);
  EXPECT_EQ(checks[2].status, Status::ok);  // no specular in the excess: not blamed
}

// A diffuse render wrong in its own way (not another term's light on top) stays wrong.
TEST(Rules, ADiffuseRenderWrongInItsOwnShapeIsNotExplainedByAnotherTerm) {
  const spec::Task task = lecture_terms();
  const auto ambient = ramp(40, 0.1f, 0.1f), diffuse = ramp(40, 0.0f, 0.8f), specular = ramp(40, 0.0f, 0.0f);
  SetupRenders renders =
      isolated_renders({ambient, diffuse, specular}, {ambient, ramp(40, 0.8f, 0.0f), specular});
  std::vector<TermCheck> checks = checks_of(task, renders);
  ASSERT_EQ(checks[1].status, Status::wrong);
  EXPECT_FALSE(blame_unswitched_leaks(task, renders, nullptr, checks));
  EXPECT_EQ(checks[1].status, Status::wrong);
  EXPECT_EQ(checks[0].status, Status::ok);
  // And a task where every term has a switch has no such rule.
  EXPECT_FALSE(blame_unswitched_leaks(three_terms(), renders, nullptr, checks));
}

// A term wrong by one factor everywhere (a strength or a constant changed) says the factor; one
// wrong in shape does not.
TEST(Rules, ATermWrongOnlyByAFactorSaysTheFactor) {
  const spec::Task task = three_terms();
  const auto diffuse = ramp(40, 0.05f, 0.6f);
  const PassRender doubled{plan::isolated_pass(Term::diffuse), row(diffuse), row(plus(diffuse, diffuse)), {}};
  const std::optional<float> factor = term_scale(task, Term::diffuse, doubled, nullptr);
  ASSERT_TRUE(factor.has_value());
  EXPECT_NEAR(*factor, 2.0f, 1e-4f);
  const TermCheck check = judge_term(task, Term::diffuse, doubled, nullptr, nullptr);
  EXPECT_EQ(check.status, Status::wrong);
  ASSERT_TRUE(check.scale.has_value());
  EXPECT_NEAR(*check.scale, 2.0f, 1e-4f);
  const PassRender reversed{plan::isolated_pass(Term::diffuse), row(diffuse), row(ramp(40, 0.6f, 0.05f)), {}};
  EXPECT_FALSE(term_scale(task, Term::diffuse, reversed, nullptr).has_value());
}

// A bias makes a term wrong when it is large enough, of one sign, on enough clean pixels, and
// not a trace far under the tolerance.
TEST(Rules, ABiasOfOneSignOverTheWholeTermFails) {
  spec::Tolerance tolerance;  // 3/255
  Comparison c;
  c.compared = 1000;
  c.support = 1000;
  c.bias_pixels = 500;
  c.bias = -0.05;
  c.bias_agreeing = 1.0;
  c.bias_mean = 0.004;  // about 1/255: a dim ambient term 5% too dark
  EXPECT_TRUE(biased(c, tolerance));
  EXPECT_TRUE(fails(c, tolerance));
  Comparison small = c;
  small.bias = -0.02;  // under kBiasShare
  EXPECT_FALSE(fails(small, tolerance));
  Comparison mixed = c;
  mixed.bias_agreeing = 0.85;  // both signs: noise, or a correct formulation that differs
  EXPECT_FALSE(fails(mixed, tolerance));
  Comparison few = c;
  few.bias_pixels = kMinBiasPixels - 1;  // a small highlight
  EXPECT_FALSE(fails(few, tolerance));
  Comparison trace = c;
  trace.bias_mean = tolerance.absolute / 20;  // far under anything a display shows
  EXPECT_FALSE(fails(trace, tolerance));
}

}  // namespace
}  // namespace grader::judge
