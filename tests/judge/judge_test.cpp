// Tests for judge/judge: term verdicts from synthetic renders of the standard passes.
#include "judge/judge.h"
#include "support/course_framework.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "plan/plan.h"
#include "report/names.h"
#include "spec/task.h"

namespace grader::judge {
namespace {

using spec::Term;

constexpr int kSize = 16;

// A tiny task: ambient + diffuse, one light, one scene, default tolerances.
spec::Task tiny_task(bool judge_geometry = false) {
  spec::Task task = testing::course_framework_task();
  task.name = "tiny";
  task.vertex_file = "tiny_vert.glsl";
  task.fragment_file = "tiny_frag.glsl";
  if (judge_geometry) task.terms.push_back({Term::geometry, 0.0, task.tolerance});
  task.terms.push_back({Term::ambient, 3.0, task.tolerance});
  task.terms.push_back({Term::diffuse, 7.0, task.tolerance});
  spec::Light light;
  light.ambient = glm::vec3(0.25f);
  light.diffuse = glm::vec3(0.9f);
  task.lights.push_back({"key", {light}, "", {}});
  spec::Scene scene;
  scene.name = "sphere";
  scene.lights = {"key"};
  task.scenes.push_back(scene);
  return task;
}

using Shade = std::function<float(int x, int y)>;

// The reference: ambient is flat; diffuse is lit from the right and zero for x <= 8, so the
// unlit side is more than half the disc.
float reference_ambient(int, int) { return 0.1f; }
float reference_diffuse(int x, int) { return std::max(0.0f, (static_cast<float>(x) - 8.5f) / 6.0f) * 0.6f; }

// What a submission computes. Each pass switches terms on and off through the uniforms, so a
// pass's render is the sum of the terms it switches on plus light no uniform controls.
struct Shader {
  Shade ambient = reference_ambient;
  Shade diffuse = reference_diffuse;
  Shade uncontrolled = [](int, int) { return 0.0f; };
  // Overrides of the sum of both terms (full and pair renders), for errors that show only there.
  std::function<float(int x, int y, float sum)> combined;
  std::vector<std::pair<int, int>> nan_pixels;  // NaN in every pass (0 * NaN is NaN)
  int shift = 0;                                // the object lands this many pixels to the right
};

bool in_disc(int x, int y, int shift) {
  const float dx = static_cast<float>(x - shift) - 7.5f, dy = static_cast<float>(y) - 7.5f;
  return dx * dx + dy * dy <= 6.5f * 6.5f;
}

Image render(const Shader& shader, const plan::Pass& pass) {
  const bool ambient_on = std::find(pass.terms.begin(), pass.terms.end(), Term::ambient) != pass.terms.end();
  const bool diffuse_on = std::find(pass.terms.begin(), pass.terms.end(), Term::diffuse) != pass.terms.end();
  Image image(kSize, kSize);
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      if (!in_disc(x, y, shader.shift)) continue;
      const std::size_t i = image.index(x, y);
      image.covered[i] = 1;
      // Shading happens in the object's own frame, so it moves with it.
      const int ox = x - shader.shift;
      float v = shader.uncontrolled(ox, y);
      float sum = (ambient_on ? shader.ambient(ox, y) : 0.0f) + (diffuse_on ? shader.diffuse(ox, y) : 0.0f);
      if (ambient_on && diffuse_on && shader.combined) sum = shader.combined(ox, y, sum);
      v += sum;
      for (std::size_t c = 0; c < 3; ++c) image.rgba[i * 4 + c] = v;
      image.rgba[i * 4 + 3] = 1.0f;
    }
  }
  for (const auto& [x, y] : shader.nan_pixels)
    for (std::size_t c = 0; c < 3; ++c)
      image.rgba[image.index(x, y) * 4 + c] = std::numeric_limits<float>::quiet_NaN();
  return image;
}

SetupRenders renders_of(const spec::Task& task, const Shader& submission, bool with_pair = false) {
  SetupRenders renders;
  renders.name = {"sphere", "key"};
  std::vector<plan::Pass> passes = plan::standard_passes(task);
  if (with_pair) passes.push_back(plan::pair_pass(Term::ambient, Term::diffuse));
  const Shader reference;
  for (const plan::Pass& pass : passes)
    renders.passes.push_back({pass, render(reference, pass), render(submission, pass), {}});
  return renders;
}

const TermCheck& check_of(const SetupJudgement& judgement, Term term) {
  auto it = std::find_if(judgement.terms.begin(), judgement.terms.end(),
                         [&](const TermCheck& c) { return c.term == term; });
  if (it != judgement.terms.end()) return *it;
  ADD_FAILURE() << "no check of " << spec::term_name(term);
  static const TermCheck none = [] {
    TermCheck c;
    c.term = Term::geometry;
    return c;
  }();
  return none;
}

const TermVerdict& verdict_of(const Judgement& judgement, Term term) {
  auto it = std::find_if(judgement.terms.begin(), judgement.terms.end(),
                         [&](const TermVerdict& v) { return v.term == term; });
  if (it != judgement.terms.end()) return *it;
  ADD_FAILURE() << "no verdict on " << spec::term_name(term);
  static const TermVerdict none = [] {
    TermVerdict v;
    v.term = Term::geometry;
    return v;
  }();
  return none;
}

const Finding* finding(const Judgement& judgement, const std::string& code) {
  auto it = std::find_if(judgement.findings.begin(), judgement.findings.end(),
                         [&](const Finding& f) { return report::code_name(f.code) == code; });
  return it == judgement.findings.end() ? nullptr : &*it;
}

std::string codes(const Judgement& judgement) {
  std::string out;
  for (const Finding& f : judgement.findings) out += report::code_name(f.code) + " ";
  return out;
}

TEST(JudgeSetup, StandardPassesAreNamedAsTheJudgeExpects) {
  const std::vector<plan::Pass> passes = plan::standard_passes(tiny_task());
  ASSERT_EQ(passes.size(), 4u);
  EXPECT_EQ(passes[0].name, "full");
  EXPECT_EQ(passes[0].kind, plan::PassKind::full);
  EXPECT_EQ(passes[1].name, "dark");
  EXPECT_EQ(passes[1].kind, plan::PassKind::dark);
  EXPECT_EQ(passes[2].name, "ambient");
  EXPECT_EQ(passes[3].name, "diffuse");
  EXPECT_EQ(passes[3].kind, plan::PassKind::isolated);
  EXPECT_EQ(plan::pair_pass(Term::ambient, Term::diffuse).name, "ambient+diffuse");
}

TEST(JudgeSetup, IdenticalSubmissionPasses) {
  const spec::Task task = tiny_task();
  const SetupJudgement j = judge_setup(task, renders_of(task, Shader{}));
  EXPECT_EQ(spec::setup_label(j.name), "sphere/key");
  ASSERT_EQ(j.terms.size(), 2u);
  for (const TermCheck& c : j.terms) {
    EXPECT_EQ(c.status, Status::ok) << spec::term_name(c.term);
    EXPECT_EQ(c.comparison.failed, 0u);
    EXPECT_GT(c.comparison.compared, 100u);
  }
  EXPECT_TRUE(j.full_ok);
  EXPECT_FALSE(j.uncontrolled_light);
  EXPECT_TRUE(j.pairs_wanted.empty());
  EXPECT_TRUE(j.findings.empty());

  const Judgement all = combine(task, {j});
  EXPECT_TRUE(all.passed);
  EXPECT_TRUE(all.findings.empty()) << codes(all);
  ASSERT_EQ(all.terms.size(), 2u);
  for (const TermVerdict& v : all.terms) {
    EXPECT_EQ(v.status, Status::ok);
    EXPECT_EQ(v.setups_judged, 1u);
    EXPECT_EQ(v.setups_wrong, 0u);
  }
}

TEST(JudgeSetup, GeometryJudgedAndRightWhenIdentical) {
  const spec::Task task = tiny_task(true);
  const SetupJudgement j = judge_setup(task, renders_of(task, Shader{}));
  EXPECT_EQ(check_of(j, Term::geometry).status, Status::ok);
  EXPECT_TRUE(combine(task, {j}).passed);
}

TEST(JudgeSetup, OnePixelShiftIsWithinTolerance) {
  const spec::Task task = tiny_task(true);
  Shader shifted;
  shifted.shift = 1;
  const SetupJudgement j = judge_setup(task, renders_of(task, shifted));
  EXPECT_EQ(check_of(j, Term::geometry).status, Status::ok);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::ok);
  EXPECT_TRUE(combine(task, {j}).passed);
}

TEST(JudgeSetup, NegativeDiffuseIsWrongAndAmbientOk) {
  const spec::Task task = tiny_task();
  Shader unclamped;
  unclamped.diffuse = [](int x, int) { return (static_cast<float>(x) - 8.5f) / 6.0f * 0.6f; };
  const SetupJudgement j = judge_setup(task, renders_of(task, unclamped));
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  const TermCheck& diffuse = check_of(j, Term::diffuse);
  EXPECT_EQ(diffuse.status, Status::wrong);
  EXPECT_EQ(diffuse.how, TermFault::negative);
  EXPECT_GT(diffuse.comparison.fail_fraction(), 0.3);
  EXPECT_FALSE(j.full_ok);
  EXPECT_FALSE(j.uncontrolled_light);

  const Judgement all = combine(task, {j});
  EXPECT_FALSE(all.passed);
  EXPECT_EQ(verdict_of(all, Term::ambient).status, Status::ok);
  const TermVerdict& v = verdict_of(all, Term::diffuse);
  EXPECT_EQ(v.status, Status::wrong);
  EXPECT_EQ(v.how, TermFault::negative);
  EXPECT_EQ(spec::setup_label(v.worst_setup), "sphere/key");
  const Finding* f = finding(all, "diffuse.negative");
  ASSERT_NE(f, nullptr) << codes(all);
  EXPECT_EQ(f->term, spec::Term::diffuse);
  EXPECT_EQ(f->severity, Severity::error);
  EXPECT_EQ(spec::setup_label(f->scene), "sphere/key");
  ASSERT_TRUE(f->pixel.has_value());
  ASSERT_TRUE(f->actual.has_value());
  EXPECT_LT((*f->actual)[0], 0.0f);
}

TEST(JudgeSetup, MissingDiffuseIsClassifiedMissing) {
  const spec::Task task = tiny_task();
  Shader none;
  none.diffuse = [](int, int) { return 0.0f; };
  const SetupJudgement j = judge_setup(task, renders_of(task, none));
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::wrong);
  EXPECT_EQ(check_of(j, Term::diffuse).how, TermFault::missing);
  EXPECT_NE(finding(combine(task, {j}), "diffuse.missing"), nullptr);
}

TEST(JudgeSetup, SharedNanIsBlamedOnTheTermWhoseReferenceIsZero) {
  // NaN shows in both isolated renders (and the full and dark ones), but only where the
  // diffuse reference is zero: pow of a negative base on the unlit side.
  const spec::Task task = tiny_task();
  Shader nan;
  nan.nan_pixels = {{4, 7}, {4, 8}, {5, 8}};
  const SetupJudgement j = judge_setup(task, renders_of(task, nan));
  const TermCheck& ambient = check_of(j, Term::ambient);
  EXPECT_EQ(ambient.status, Status::ok);
  EXPECT_EQ(ambient.comparison.non_finite, 0u);
  const TermCheck& diffuse = check_of(j, Term::diffuse);
  EXPECT_EQ(diffuse.status, Status::wrong);
  EXPECT_EQ(diffuse.how, TermFault::nan);
  EXPECT_EQ(diffuse.comparison.non_finite, 3u);
  EXPECT_FALSE(j.uncontrolled_light) << "the shared NaN is not light in the dark pass";

  const Judgement all = combine(task, {j});
  EXPECT_FALSE(all.passed);
  EXPECT_EQ(verdict_of(all, Term::ambient).status, Status::ok);
  EXPECT_EQ(verdict_of(all, Term::diffuse).non_finite, 3u);
  const Finding* f = finding(all, "diffuse.nan");
  ASSERT_NE(f, nullptr) << codes(all);
  ASSERT_TRUE(f->pixel.has_value());
  EXPECT_EQ((*f->pixel)[0], 4);
  EXPECT_EQ((*f->pixel)[1], 7);
  EXPECT_EQ(finding(all, "ambient.nan"), nullptr) << codes(all);
  EXPECT_EQ(finding(all, "light.uncontrolled"), nullptr) << codes(all);
}

TEST(JudgeSetup, SharedNanWhereNoTermIsZeroIsBlamedOnBoth) {
  const spec::Task task = tiny_task();
  Shader nan;
  nan.nan_pixels = {{11, 7}, {12, 8}};  // both references are lit there
  const SetupJudgement j = judge_setup(task, renders_of(task, nan));
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::wrong);
  EXPECT_EQ(check_of(j, Term::ambient).how, TermFault::nan);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::wrong);
  EXPECT_EQ(check_of(j, Term::diffuse).how, TermFault::nan);
}

TEST(JudgeSetup, NanInOneIsolatedRenderIsThatTerms) {
  const spec::Task task = tiny_task();
  SetupRenders renders = renders_of(task, Shader{});
  for (PassRender& r : renders.passes)
    if (r.pass.name == "ambient")
      r.submission.rgba[r.submission.index(7, 7) * 4] = std::numeric_limits<float>::infinity();
  const SetupJudgement j = judge_setup(task, renders);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::wrong);
  EXPECT_EQ(check_of(j, Term::ambient).how, TermFault::nan);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::ok);
}

TEST(JudgeSetup, DarkPassThatIsNotDarkIsUncontrolledLight) {
  // A hard-coded 0.2 is added in every pass: no uniform switches it off.
  const spec::Task task = tiny_task();
  Shader constant;
  constant.uncontrolled = [](int, int) { return 0.2f; };
  const SetupJudgement j = judge_setup(task, renders_of(task, constant));
  EXPECT_TRUE(j.uncontrolled_light);
  EXPECT_GT(j.dark.failed, 100u);
  // Subtracting the dark renders keeps the constant off each term.
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::ok);

  const Judgement all = combine(task, {j});
  EXPECT_FALSE(all.passed);
  const Finding* f = finding(all, "light.uncontrolled");
  ASSERT_NE(f, nullptr) << codes(all);
  EXPECT_EQ(f->severity, Severity::error);
  EXPECT_EQ(f->term, spec::Term::ambient);
  EXPECT_EQ(spec::setup_label(f->scene), "sphere/key");
  ASSERT_TRUE(f->actual.has_value());
  EXPECT_NEAR((*f->actual)[0], 0.2f, 1e-6f);
  ASSERT_TRUE(f->expected.has_value());
  EXPECT_NEAR((*f->expected)[0], 0.0f, 1e-6f);
}

TEST(JudgeSetup, UncontrolledLightIsNotBlamedOnATermThroughThePairs) {
  // As the session does it: judge, render the pairs it asks for, judge again. The constant
  // light makes the sum too bright; that is light.uncontrolled, not a term that is "negative
  // where it should be zero".
  const spec::Task task = tiny_task();
  Shader constant;
  constant.uncontrolled = [](int, int) { return 0.2f; };
  SetupJudgement j = judge_setup(task, renders_of(task, constant));
  if (!j.pairs_wanted.empty()) j = judge_setup(task, renders_of(task, constant, true));
  EXPECT_TRUE(j.uncontrolled_light);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok)
      << report::fault_name(check_of(j, Term::ambient).how);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::ok)
      << report::fault_name(check_of(j, Term::diffuse).how);
  const Judgement all = combine(task, {j});
  EXPECT_NE(finding(all, "light.uncontrolled"), nullptr) << codes(all);
  EXPECT_EQ(finding(all, "diffuse.hidden_negative"), nullptr) << codes(all);
}

TEST(JudgeSetup, WrongSumWithRightTermsWantsThePair) {
  // Each term right alone, the sum too dark on the unlit side: a term negative where it
  // should be zero that hides when it is alone.
  const spec::Task task = tiny_task();
  Shader hidden;
  hidden.combined = [](int x, int, float sum) { return x <= 8 ? sum - 0.08f : sum; };
  const SetupJudgement j = judge_setup(task, renders_of(task, hidden));
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::ok);
  EXPECT_FALSE(j.full_ok);
  ASSERT_EQ(j.pairs_wanted.size(), 1u);
  EXPECT_EQ(j.pairs_wanted[0].name, "ambient+diffuse");
  EXPECT_EQ(j.pairs_wanted[0].kind, plan::PassKind::pair);
  EXPECT_TRUE(j.findings.empty()) << "no verdict on the sum before the pair is rendered";
}

TEST(JudgeSetup, PairRenderBlamesTheTermThatIsZeroThere) {
  const spec::Task task = tiny_task();
  Shader hidden;
  hidden.combined = [](int x, int, float sum) { return x <= 8 ? sum - 0.08f : sum; };
  const SetupJudgement j = judge_setup(task, renders_of(task, hidden, true));
  EXPECT_TRUE(j.pairs_wanted.empty());
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  const TermCheck& diffuse = check_of(j, Term::diffuse);
  EXPECT_EQ(diffuse.status, Status::wrong);
  EXPECT_EQ(diffuse.how, TermFault::hidden_negative);
  ASSERT_TRUE(diffuse.partner.has_value());
  EXPECT_EQ(*diffuse.partner, Term::ambient);

  const Judgement all = combine(task, {j});
  EXPECT_FALSE(all.passed);
  const Finding* f = finding(all, "diffuse.hidden_negative");
  ASSERT_NE(f, nullptr) << codes(all);
  EXPECT_NE(f->message.find("ambient"), std::string::npos) << f->message;
}

TEST(JudgeSetup, PairThatIsRightGivesCombinedWrong) {
  // Only the full render is off: the pair cannot explain it.
  const spec::Task task = tiny_task();
  Shader reference;
  SetupRenders renders = renders_of(task, reference, true);
  for (PassRender& r : renders.passes)
    if (r.pass.name == "full")
      for (std::size_t i = 0; i < r.submission.pixel_count(); ++i) r.submission.rgba[i * 4 + 1] *= 0.5f;
  const SetupJudgement j = judge_setup(task, renders);
  EXPECT_FALSE(j.full_ok);
  EXPECT_TRUE(j.pairs_wanted.empty());
  ASSERT_EQ(j.findings.size(), 1u);
  EXPECT_EQ(j.findings[0].code, FindingCode{Rule::combined_wrong});
  const Judgement all = combine(task, {j, j});
  EXPECT_FALSE(all.passed);
  EXPECT_EQ(std::count_if(all.findings.begin(), all.findings.end(),
                          [](const Finding& f) { return f.code == FindingCode{Rule::combined_wrong}; }),
            1)
      << "reported once, however many setups show it";
}

TEST(JudgeSetup, MisplacedGeometryLeavesLightingUntested) {
  const spec::Task task = tiny_task(true);
  Shader moved;
  moved.shift = 6;
  const SetupJudgement j = judge_setup(task, renders_of(task, moved));
  const TermCheck& geometry = check_of(j, Term::geometry);
  EXPECT_EQ(geometry.status, Status::wrong);
  EXPECT_EQ(geometry.how, TermFault::misplaced);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::untested);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::untested);

  const Judgement all = combine(task, {j});
  EXPECT_FALSE(all.passed);
  EXPECT_EQ(verdict_of(all, Term::geometry).status, Status::wrong);
  EXPECT_EQ(verdict_of(all, Term::ambient).status, Status::untested);
  EXPECT_EQ(verdict_of(all, Term::ambient).setups_judged, 0u);
  EXPECT_EQ(verdict_of(all, Term::diffuse).status, Status::untested);
  const Finding* f = finding(all, "geometry.misplaced");
  ASSERT_NE(f, nullptr) << codes(all);
  EXPECT_EQ(f->term, spec::Term::geometry);
}

TEST(JudgeSetup, MisplacedGeometryGatesEvenWhenGeometryIsNotScored) {
  const spec::Task task = tiny_task(false);
  Shader moved;
  moved.shift = 6;
  const SetupJudgement j = judge_setup(task, renders_of(task, moved));
  ASSERT_EQ(j.terms.size(), 2u);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::untested);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::untested);
  EXPECT_FALSE(combine(task, {j}).passed);
}

TEST(JudgeCombine, WrongInOneSetupOfTwoIsWrong) {
  const spec::Task task = tiny_task();
  Shader unclamped;
  unclamped.diffuse = [](int x, int) { return (static_cast<float>(x) - 8.5f) / 6.0f * 0.6f; };
  SetupRenders good = renders_of(task, Shader{});
  good.name = {"sphere", "front"};
  SetupRenders bad = renders_of(task, unclamped);
  bad.name = {"sphere", "back"};
  const Judgement all = combine(task, {judge_setup(task, good), judge_setup(task, bad)});
  const TermVerdict& diffuse = verdict_of(all, Term::diffuse);
  EXPECT_EQ(diffuse.status, Status::wrong);
  EXPECT_EQ(diffuse.setups_judged, 2u);
  EXPECT_EQ(diffuse.setups_wrong, 1u);
  EXPECT_EQ(spec::setup_label(diffuse.worst_setup), "sphere/back");
  EXPECT_EQ(verdict_of(all, Term::ambient).setups_judged, 2u);
  EXPECT_EQ(verdict_of(all, Term::ambient).status, Status::ok);
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(NanBlame, IsDecidedOverEverySetupTogether) {
  const spec::Task task = tiny_task();
  // In one setup the NaN sits where the diffuse reference is zero: alone, that blames diffuse.
  Shader unlit_nan;
  for (int y = 6; y <= 9; ++y) unlit_nan.nan_pixels.emplace_back(4, y);
  const SetupRenders first = renders_of(task, unlit_nan);
  const std::vector<bool> alone = blame_shared_nan(task, {first});
  ASSERT_EQ(alone.size(), 2u);  // ambient, diffuse
  EXPECT_FALSE(alone[0]);
  EXPECT_TRUE(alone[1]);
  // In another setup the same shader has NaN where diffuse is lit: over both, no term is zero
  // on 95% of the NaN pixels, so no single term can be blamed and every term is.
  Shader lit_nan;
  for (int y = 4; y <= 11; ++y) lit_nan.nan_pixels.emplace_back(12, y);
  const SetupRenders second = renders_of(task, lit_nan);
  const std::vector<bool> together = blame_shared_nan(task, {first, second});
  EXPECT_TRUE(together[0]);
  EXPECT_TRUE(together[1]);
  // judge_setup follows the blame it is given.
  const SetupJudgement j = judge_setup(task, first, &together);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::wrong);
  EXPECT_EQ(check_of(j, Term::diffuse).status, Status::wrong);
  const SetupJudgement k = judge_setup(task, first, &alone);
  EXPECT_EQ(check_of(k, Term::ambient).status, Status::ok);
  EXPECT_EQ(check_of(k, Term::diffuse).how, TermFault::nan);
}

TEST(NanBlame, NoSharedNanBlamesNothing) {
  const spec::Task task = tiny_task();
  const std::vector<bool> blame = blame_shared_nan(task, {renders_of(task, Shader{})});
  EXPECT_EQ(blame, (std::vector<bool>{false, false}));
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(NanBlame, AnOverflowIsBlamedOnTheTermWhoseRenderHoldsInf) {
  const spec::Task task = tiny_task();
  SetupRenders renders = renders_of(task, Shader{});
  // The diffuse term overflows to Inf; multiplied by ambient's zero coefficient it is NaN there.
  for (PassRender& render : renders.passes) {
    for (int y = 6; y <= 9; ++y) {
      const std::size_t i = render.submission.index(12, y);
      const float value = render.pass.name == "diffuse" ? std::numeric_limits<float>::infinity()
                                                        : std::numeric_limits<float>::quiet_NaN();
      for (std::size_t c = 0; c < 3; ++c) render.submission.rgba[i * 4 + c] = value;
    }
  }
  // Diffuse is lit at x = 12, so the zero rule alone would blame no term, hence every term.
  EXPECT_EQ(blame_shared_nan(task, {renders}), (std::vector<bool>{false, true}));
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(NanBlame, AClearMajorityIsBlamedWhenNoTermFitsEverywhere) {
  const spec::Task task = tiny_task();
  // A per-vertex NaN spreads over whole triangles: 7 of its 10 pixels lie where diffuse should
  // be dark, 3 where it is lit; ambient is lit on all of them.
  Shader spread;
  for (int y = 4; y <= 10; ++y) spread.nan_pixels.emplace_back(4, y);
  for (int y = 6; y <= 8; ++y) spread.nan_pixels.emplace_back(12, y);
  EXPECT_EQ(blame_shared_nan(task, {renders_of(task, spread)}), (std::vector<bool>{false, true}));
  // Half and half is no clear majority: every term is blamed.
  Shader even;
  for (int y = 5; y <= 9; ++y) {
    even.nan_pixels.emplace_back(4, y);
    even.nan_pixels.emplace_back(12, y);
  }
  EXPECT_EQ(blame_shared_nan(task, {renders_of(task, even)}), (std::vector<bool>{true, true}));
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(PassRenderKeeps, WhatItDerivesFromTheReferenceOncePerKey) {
  Image reference(4, 4);
  for (std::size_t i = 0; i < reference.pixel_count(); ++i) {
    reference.covered[i] = 1;
    reference.rgba[i * 4] = 0.25f * static_cast<float>(i % 4);
  }
  const PassRender pass{plan::full_pass(), reference, reference, std::vector<float>(16, 0.1f)};
  spec::Tolerance tolerance;
  const std::vector<float>& with = pass.tolerance(tolerance, true);
  EXPECT_EQ(&with, &pass.tolerance(tolerance, true));  // made once
  EXPECT_FLOAT_EQ(with[0], tolerance.absolute + tolerance.sensitivity * 0.1f);
  const std::vector<float>& without = pass.tolerance(tolerance, false);
  EXPECT_NE(&with, &without);
  EXPECT_FLOAT_EQ(without[0], tolerance.absolute);
  spec::Tolerance wider = tolerance;
  wider.absolute = 0.1f;
  EXPECT_FLOAT_EQ(pass.tolerance(wider, false)[0], 0.1f);
  EXPECT_EQ(&with, &pass.tolerance(tolerance, true));  // still where it was
  const ReferenceView& display = pass.view(ValueMode::display, nullptr);
  EXPECT_EQ(&display, &pass.view(ValueMode::display, nullptr));
  EXPECT_NE(&display, &pass.view(ValueMode::contribution, nullptr));
  const ReferenceView& based = pass.view(ValueMode::display, &reference);
  EXPECT_NE(&display, &based);
  EXPECT_FLOAT_EQ(based.value[3][0], 0.0f);  // the base taken off
  EXPECT_FLOAT_EQ(display.value[3][0], 0.75f);
}

}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

// A task of three terms and one setup whose renders are drawn per term and pixel:
// `reference(term, x, y)` is a term's reference value, `submission(pass, x, y)` the submission's
// value in a pass, or nothing for the reference's own sum.
using PassShade = std::function<std::optional<float>(const plan::Pass& pass, int x, int y)>;
spec::Task three_term_task() {
  spec::Task task = tiny_task();
  task.terms.push_back({Term::specular, 4.0, task.tolerance});
  return task;
}
SetupRenders three_term_renders(const spec::Task& task, const std::function<float(Term, int, int)>& reference,
                                const PassShade& submission) {
  SetupRenders renders;
  renders.name = {"scene", "light"};
  for (const plan::Pass& pass : plan::standard_passes(task)) {
    Image expected(kSize, kSize), actual(kSize, kSize);
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        if (!in_disc(x, y, 0)) continue;
        const std::size_t i = expected.index(x, y);
        expected.covered[i] = actual.covered[i] = 1;
        float sum = 0;
        for (Term term : pass.terms)
          if (task.judged(term)) sum += reference(term, x, y);
        const float value = submission(pass, x, y).value_or(sum);
        for (std::size_t c = 0; c < 3; ++c) {
          expected.rgba[i * 4 + c] = sum;
          actual.rgba[i * 4 + c] = value;
        }
        expected.rgba[i * 4 + 3] = actual.rgba[i * 4 + 3] = 1.0f;
      }
    }
    renders.passes.push_back({pass, std::move(expected), std::move(actual), {}});
  }
  return renders;
}
bool switches_on(const plan::Pass& pass, Term term) {
  return std::find(pass.terms.begin(), pass.terms.end(), term) != pass.terms.end();
}

// The spot light's millimetre scene with the normal never normalized (1000 long there): the
// specular pow overflows to Inf wherever the base is over 1. Inside the cone the specular render
// holds the Inf; outside it the cone's zero factor makes it NaN (0 * Inf), and so do the zero
// coefficients of every other render. Ambient made none of it.
TEST(NanBlame, AnOverflowIsNotBlamedOnATermThatOnlyItsZeroCoefficientsReach) {
  const spec::Task task = three_term_task();
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  auto in_cone = [](int x) { return x >= 11; };
  const SetupRenders renders = three_term_renders(
      task,
      [&](Term term, int x, int) {
        if (term == Term::ambient) return 0.1f;
        if (term == Term::diffuse) return in_cone(x) ? 0.5f : 0.0f;
        return x >= 12 ? 0.4f : 0.0f;  // the highlight, in the cone
      },
      [&](const plan::Pass& pass, int x, int y) -> std::optional<float> {
        if (y < 3 || y > 12) return std::nullopt;  // where the base of pow is over 1
        return switches_on(pass, Term::specular) && in_cone(x) ? inf : nan;
      });
  // No term holds Inf on half of the shared pixels, and no term's reference is zero on 95% of
  // them or on a clear majority: read as a whole, every term would be blamed.
  const std::vector<bool> blame = blame_shared_nan(task, {renders});
  EXPECT_EQ(blame, (std::vector<bool>{false, true, true}));  // ambient, diffuse, specular
  const SetupJudgement j = judge_setup(task, renders, &blame);
  EXPECT_EQ(check_of(j, Term::ambient).status, Status::ok);
  EXPECT_EQ(check_of(j, Term::ambient).comparison.non_finite, 0u);
  EXPECT_EQ(check_of(j, Term::specular).status, Status::wrong);
  EXPECT_EQ(check_of(j, Term::specular).how, TermFault::nan);
}

// A per-vertex pow of a negative base (Gouraud) spreads NaN over whole triangles: here over the
// dark side, where diffuse and specular are both zero and so tell nothing, and over a band where
// diffuse is lit and only the specular is zero, and a little into the highlight.
TEST(NanBlame, PixelsWhereTwoTermsAreZeroDoNotDecideTheMajority) {
  const spec::Task task = three_term_task();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const SetupRenders renders = three_term_renders(
      task,
      [](Term term, int x, int) {
        if (term == Term::ambient) return 0.1f;
        if (term == Term::diffuse) return x >= 6 ? 0.5f : 0.0f;
        return x >= 12 ? 0.4f : 0.0f;
      },
      [&](const plan::Pass&, int x, int y) -> std::optional<float> {
        const bool spread = (x <= 5 && y >= 4 && y <= 11) || (x >= 6 && x <= 12 && y >= 6 && y <= 9);
        return spread ? std::optional<float>(nan) : std::nullopt;
      });
  EXPECT_EQ(blame_shared_nan(task, {renders}), (std::vector<bool>{false, false, true}));
}
}  // namespace
}  // namespace grader::judge

namespace grader::judge {
namespace {

TEST(TermFinding, ANonFiniteTermSaysHowManyPixelsWhereAndWhetherNanOrInf) {
  TermVerdict v;
  v.term = Term::specular;
  v.status = Status::wrong;
  v.how = TermFault::nan;
  v.worst_setup = spec::SetupName{"sphere", "key"};
  v.worst_non_finite = 37;
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  v.pixel = PixelReport{12, 40, {0.1f, 0.2f, 0.3f}, {nan, nan, nan}, nan, 0.025f};
  Finding f = term_finding(tiny_task(), v);
  EXPECT_EQ(report::code_name(f.code), "specular.nan");
  EXPECT_EQ(f.term, spec::Term::specular);
  EXPECT_EQ(spec::setup_label(f.scene), "sphere/key");
  EXPECT_NE(f.message.find("NaN or Inf"), std::string::npos) << f.message;
  EXPECT_NE(f.message.find("37 pixels"), std::string::npos) << f.message;
  EXPECT_NE(f.message.find("sphere/key"), std::string::npos) << f.message;
  EXPECT_NE(f.message.find("NaN (not a number)"), std::string::npos) << f.message;
  // The usual causes of both.
  EXPECT_NE(f.hint.find("pow()"), std::string::npos) << f.hint;
  EXPECT_NE(f.hint.find("normalize()"), std::string::npos) << f.hint;
  EXPECT_NE(f.hint.find("overflow"), std::string::npos) << f.hint;
  ASSERT_TRUE(f.pixel.has_value());
  EXPECT_EQ((*f.pixel)[0], 12);
  EXPECT_EQ((*f.pixel)[1], 40);
  ASSERT_TRUE(f.tolerance.has_value());  // the threshold at that pixel
  EXPECT_FLOAT_EQ(*f.tolerance, 0.025f);

  v.pixel->actual = {inf, 0.5f, inf};  // an overflow is told apart
  f = term_finding(tiny_task(), v);
  EXPECT_EQ(report::code_name(f.code), "specular.nan");  // the code stays
  EXPECT_NE(f.message.find("Inf (an overflow)"), std::string::npos) << f.message;
  EXPECT_EQ(f.message.find("NaN (not a number)"), std::string::npos) << f.message;
}

TEST(TermFinding, AWrongTermGivesTheToleranceAtItsWorstPixel) {
  TermVerdict v;
  v.term = Term::diffuse;
  v.status = Status::wrong;
  v.how = TermFault::wrong;
  v.worst_setup = spec::SetupName{"sphere", "key"};
  v.fail_fraction = 0.2;
  v.pixel = PixelReport{3, 4, {0.5f, 0.5f, 0.5f}, {0.1f, 0.1f, 0.1f}, 0.4f, 0.0312f};
  const Finding f = term_finding(tiny_task(), v);
  ASSERT_TRUE(f.tolerance.has_value());
  EXPECT_FLOAT_EQ(*f.tolerance, 0.0312f);
}

// The feedback speaks the task's style: a lecture task's recipe ends with the object's colour, a
// strength held in the shader is written as its value (the diffuse strength 1 left out), and a
// held exponent is named as the value the assignment fixes.
TEST(TermFinding, TheRecipeNamesTheObjectColourAndTheConstantsTheShaderHolds) {
  spec::Task task = tiny_task();
  task.terms.push_back({Term::specular, 1.0, task.tolerance});
  task.interface.uniforms.erase(std::remove_if(task.interface.uniforms.begin(), task.interface.uniforms.end(),
                                               [](const spec::UniformBinding& b) {
                                                 return b.role == spec::Role::kd || b.role == spec::Role::shininess;
                                               }),
                                task.interface.uniforms.end());
  task.interface.uniforms.push_back({spec::Role::object_colour, 0, "uColor", {}});
  task.interface.constants = {spec::Role::kd, spec::Role::shininess};
  task.scenes.front().material.kd = glm::vec3(1.0f);
  task.scenes.front().material.shininess = 32.0f;
  TermVerdict v;
  v.status = Status::wrong;
  v.worst_setup = spec::SetupName{"sphere", "key"};
  v.term = Term::diffuse;
  const Finding diffuse = term_finding(task, v);
  EXPECT_NE(diffuse.hint.find("diffuse = uLightDiffuse * max(dot(n, l), 0.0)"), std::string::npos) << diffuse.hint;
  EXPECT_NE(diffuse.hint.find("the sum of the terms is multiplied by uColor"), std::string::npos) << diffuse.hint;
  v.term = Term::specular;
  const Finding specular = term_finding(task, v);
  EXPECT_NE(specular.hint.find("32 (the exponent the assignment fixes)"), std::string::npos) << specular.hint;
  v.term = Term::diffuse;
  v.scale = 0.8f;
  const Finding scaled = term_finding(task, v);
  EXPECT_NE(scaled.message.find("0.80 times as bright as expected"), std::string::npos) << scaled.message;
  EXPECT_NE(scaled.hint.find("The assignment fixes the diffuse strength at 1; yours looks like 0.8."),
            std::string::npos)
      << scaled.hint;
  v.how = TermFault::not_switched;
  v.term = Term::ambient;
  v.partner = Term::diffuse;
  v.scale.reset();
  const Finding held = term_finding(task, v);
  EXPECT_EQ(report::code_name(held.code), "ambient.not_switched");
  EXPECT_NE(held.message.find("stays on when uKa and uLightAmbient are zero: it shows in the render of the diffuse "
                              "term alone"),
            std::string::npos)
      << held.message;
}

TEST(JudgeCombine, ATermWrongOnlyThroughNanHasAnUnboundedExcess) {
  const spec::Task task = tiny_task();
  Shader nan;
  nan.nan_pixels = {{4, 7}, {4, 8}, {5, 8}};  // where the diffuse reference is zero: diffuse's
  const Judgement all = combine(task, {judge_setup(task, renders_of(task, nan))});
  const TermVerdict& diffuse = verdict_of(all, Term::diffuse);
  ASSERT_EQ(diffuse.status, Status::wrong);
  EXPECT_TRUE(std::isinf(diffuse.worst_excess)) << diffuse.worst_excess;
  EXPECT_EQ(verdict_of(all, Term::ambient).worst_excess, 0.0f);
}

}  // namespace
}  // namespace grader::judge
