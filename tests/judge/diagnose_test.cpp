// Tests for judge/diagnose: naming the library mistake that explains a wrong term, with a test
// double for the mistakes' renders (no engine).
#include "judge/diagnose.h"

#include <cstdlib>
#include <functional>
#include <list>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "core/image.h"
#include "plan/plan.h"
#include "spec/task.h"

namespace grader::judge {
namespace {

using spec::Term;

constexpr int kSize = 8;

// One grey level over the whole image, all of it covered.
Image flat(float value) {
  Image image(kSize, kSize);
  for (std::size_t i = 0; i < image.pixel_count(); ++i) {
    image.covered[i] = 1;
    for (int c = 0; c < 3; ++c) image.rgba[i * 4 + c] = value;
    image.rgba[i * 4 + 3] = 1.0f;
  }
  return image;
}

spec::Mistake mistake(const std::string& code, std::vector<Term> terms) {
  spec::Mistake m;
  m.name = code;
  m.code = code;
  m.terms = std::move(terms);
  m.message = "message of " + code;
  m.hint = "hint of " + code;
  return m;
}

// Ambient and diffuse judged; two library mistakes.
spec::Task task_with_mistakes() {
  spec::Task task;
  task.name = "tiny";
  task.terms.push_back({Term::ambient, 1.0, task.tolerance});
  task.terms.push_back({Term::diffuse, 1.0, task.tolerance});
  task.mistakes.push_back(mistake("diffuse.halved", {Term::diffuse}));
  task.mistakes.push_back(mistake("ambient.and_diffuse", {Term::ambient, Term::diffuse}));
  return task;
}

// The submission's renders of one setup: its diffuse alone and its full picture.
std::vector<SetupRenders> submission(float diffuse, float full) {
  SetupRenders setup;
  setup.name = {"square", "key"};
  setup.passes.push_back({plan::isolated_pass(Term::diffuse), flat(diffuse), flat(diffuse)});
  setup.passes.push_back({plan::full_pass(), flat(full), flat(full)});
  return {setup};
}

// The mistakes' renders from a table, and which were asked for.
class FakeMistakes : public MistakeRenders {
 public:
  std::map<std::tuple<std::size_t, std::string>, Image> images;
  // A family's renders: made from its parameter's value, by mistake.
  std::map<std::size_t, std::function<Image(const std::string& value, const plan::Pass&)>> families;
  std::vector<std::string> asked;
  const Image* mistake_render(std::size_t mistake, const std::string& value, std::size_t,
                              const plan::Pass& pass) override {
    asked.push_back(std::to_string(mistake) + ":" + pass.name + (value.empty() ? "" : "@" + value));
    if (auto family = families.find(mistake); family != families.end()) {
      drawn.push_back(family->second(value, pass));
      return &drawn.back();
    }
    auto found = images.find({mistake, pass.name});
    return found == images.end() ? nullptr : &found->second;
  }
  std::list<Image> drawn;
  std::map<std::string, Image> submission_images;  // by pass name
  const Image* submission_render(std::size_t, const plan::Pass& pass) override {
    asked.push_back("submission:" + pass.name);
    auto found = submission_images.find(pass.name);
    return found == submission_images.end() ? nullptr : &found->second;
  }
};

// Nothing covered: an object that is nowhere on screen.
Image nothing() { return Image(kSize, kSize); }

// Geometry judged; two library mistakes that both draw nothing in the scene.
spec::Task task_with_invisible_mistakes() {
  spec::Task task;
  task.name = "tiny";
  task.terms.push_back({Term::geometry, 0.0, task.tolerance});
  task.terms.push_back({Term::diffuse, 1.0, task.tolerance});
  task.mistakes.push_back(mistake("geometry.no_projection", {Term::geometry}));
  task.mistakes.push_back(mistake("geometry.behind_camera", {Term::geometry}));
  return task;
}

Finding geometry_finding() {
  Finding f;
  f.term = Term::geometry;
  f.code = TermFaultCode{Term::geometry, TermFault::misplaced};
  f.message = "Your object is not where it should be.";
  return f;
}

std::vector<SetupRenders> nothing_on_screen() {
  SetupRenders setup;
  setup.name = {"square", "key"};
  setup.passes.push_back({plan::full_pass(), flat(0.5f), nothing()});
  return {setup};
}

Finding diffuse_finding() {
  Finding f;
  f.term = Term::diffuse;
  f.code = TermFaultCode{Term::diffuse, TermFault::wrong};
  f.message = "Your diffuse term differs.";
  f.scene = spec::SetupName{"square", "key"};
  return f;
}

TEST(Diagnose, NamesTheMistakeWhoseRendersAgree) {
  const spec::Task task = task_with_mistakes();
  FakeMistakes mistakes;
  mistakes.images[{0, "diffuse"}] = flat(0.25f);
  mistakes.images[{0, "full"}] = flat(0.4f);
  std::vector<Finding> findings{diffuse_finding()};
  explain_findings(task, submission(0.25f, 0.4f), {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, FindingCode{MistakeCode{"diffuse.halved"}});
  ASSERT_NE(explaining_mistake(findings[0]), nullptr);
  EXPECT_EQ(explaining_mistake(findings[0])->code, "diffuse.halved");
  EXPECT_EQ(findings[0].message, "message of diffuse.halved It shows most in scene square/key.");
  EXPECT_DOUBLE_EQ(findings[0].agreement, 1.0);
  // The mistake that would make ambient wrong too is never rendered: ambient is right.
  for (const std::string& call : mistakes.asked) EXPECT_EQ(call.rfind("0:", 0), 0u) << call;
}

// The full pictures of every setup are drawn only to break a tie: a mistake that alone agrees on
// its term is named without them; two that agree as well on it are told apart by them.
TEST(Diagnose, TheFullPictureIsDrawnOnlyToBreakATie) {
  spec::Task task = task_with_mistakes();
  task.mistakes.push_back(mistake("diffuse.quartered", {Term::diffuse}));
  FakeMistakes mistakes;
  mistakes.images[{0, "diffuse"}] = flat(0.25f);
  mistakes.images[{0, "full"}] = flat(0.9f);  // unlike the submission's, but never looked at
  mistakes.images[{2, "diffuse"}] = flat(0.6f);  // disagrees
  std::vector<Finding> findings{diffuse_finding()};
  explain_findings(task, submission(0.25f, 0.4f), {Term::diffuse}, mistakes, findings);
  ASSERT_NE(explaining_mistake(findings[0]), nullptr);
  EXPECT_EQ(explaining_mistake(findings[0])->code, "diffuse.halved");
  EXPECT_EQ(mistakes.asked, (std::vector<std::string>{"0:diffuse", "2:diffuse"}));

  // Both agree on the diffuse term alone: the one whose picture is the submission's is named,
  // though it comes later in the library.
  mistakes.images[{2, "diffuse"}] = flat(0.25f);
  mistakes.images[{2, "full"}] = flat(0.4f);
  mistakes.asked.clear();
  findings = {diffuse_finding()};
  explain_findings(task, submission(0.25f, 0.4f), {Term::diffuse}, mistakes, findings);
  ASSERT_NE(explaining_mistake(findings[0]), nullptr);
  EXPECT_EQ(explaining_mistake(findings[0])->code, "diffuse.quartered");
  EXPECT_EQ(mistakes.asked, (std::vector<std::string>{"0:diffuse", "2:diffuse", "2:full", "0:full"}));
}

// A tie is not evidence: when the term alone is black, every mistake that leaves it black
// agrees; only the whole picture can confirm one, and when it does not, none is named.
TEST(Diagnose, OnABlackTermOnlyTheWholePictureConfirmsAMistake) {
  spec::Task task = task_with_mistakes();
  task.mistakes.push_back(mistake("diffuse.missing", {Term::diffuse}));
  FakeMistakes mistakes;
  mistakes.images[{0, "diffuse"}] = flat(0.0f);  // both leave diffuse black alone
  mistakes.images[{2, "diffuse"}] = flat(0.0f);
  mistakes.images[{0, "full"}] = flat(0.7f);  // neither gives the submission's picture
  mistakes.images[{2, "full"}] = flat(0.1f);
  std::vector<Finding> findings{diffuse_finding()};
  findings[0].hint = "Compare.";
  explain_findings(task, submission(0.0f, 0.4f), {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, (FindingCode{TermFaultCode{Term::diffuse, TermFault::wrong}}));
  EXPECT_EQ(explaining_mistake(findings[0]), nullptr);
  EXPECT_EQ(findings[0].hint,
            "Compare. It renders like the known mistakes diffuse.halved, diffuse.missing; the renders cannot "
            "tell which, if any, it is.");
  // When one mistake's whole picture is the submission's, it is the one.
  mistakes.images[{2, "full"}] = flat(0.4f);
  findings = {diffuse_finding()};
  explain_findings(task, submission(0.0f, 0.4f), {Term::diffuse}, mistakes, findings);
  ASSERT_NE(explaining_mistake(findings[0]), nullptr);
  EXPECT_EQ(explaining_mistake(findings[0])->code, "diffuse.missing");
}

TEST(Diagnose, ClaimsNothingWhenNoMistakeAgrees) {
  const spec::Task task = task_with_mistakes();
  FakeMistakes mistakes;
  mistakes.images[{0, "diffuse"}] = flat(0.6f);  // far from the submission's 0.25
  mistakes.images[{0, "full"}] = flat(0.4f);
  std::vector<Finding> findings{diffuse_finding()};
  explain_findings(task, submission(0.25f, 0.4f), {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, (FindingCode{TermFaultCode{Term::diffuse, TermFault::wrong}}));
  EXPECT_EQ(explaining_mistake(findings[0]), nullptr);
}

TEST(Diagnose, AMistakeThatCannotBeDrawnExplainsNothing) {
  const spec::Task task = task_with_mistakes();
  FakeMistakes mistakes;  // every render nullptr: the mistake's shaders do not build
  std::vector<Finding> findings{diffuse_finding()};
  explain_findings(task, submission(0.25f, 0.4f), {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, (FindingCode{TermFaultCode{Term::diffuse, TermFault::wrong}}));
  EXPECT_FALSE(mistakes.asked.empty());
}

TEST(Diagnose, OnlyErrorFindingsWithTheirTermsCodeAreExplained) {
  const spec::Task task = task_with_mistakes();
  FakeMistakes mistakes;
  mistakes.images[{0, "diffuse"}] = flat(0.25f);
  mistakes.images[{0, "full"}] = flat(0.4f);
  Finding warning = diffuse_finding();
  warning.severity = Severity::warning;
  Finding other = diffuse_finding();
  other.code = Rule::interface_uniform_unused;  // about the diffuse term, but not its verdict
  std::vector<Finding> findings{warning, other};
  explain_findings(task, submission(0.25f, 0.4f), {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, (FindingCode{TermFaultCode{Term::diffuse, TermFault::wrong}}));
  EXPECT_EQ(findings[1].code, FindingCode{Rule::interface_uniform_unused});
  EXPECT_TRUE(mistakes.asked.empty());
}

// Every mistake that draws nothing agrees with a submission that draws nothing, full picture
// and all: the close-up, where skipping the projection still draws the object, tells them apart.
TEST(Diagnose, GeometryThatDrawsNothingIsToldApartByTheCloseUp) {
  const spec::Task task = task_with_invisible_mistakes();
  FakeMistakes mistakes;
  mistakes.images[{0, "full"}] = nothing();
  mistakes.images[{1, "full"}] = nothing();
  mistakes.images[{0, "close-up"}] = flat(0.3f);  // without a projection the close-up is on screen
  mistakes.images[{1, "close-up"}] = nothing();
  // A submission that skips the projection: on screen in the close-up like mistake 0.
  mistakes.submission_images["close-up"] = flat(0.3f);
  std::vector<Finding> findings{geometry_finding()};
  explain_findings(task, nothing_on_screen(), {Term::geometry}, mistakes, findings);
  EXPECT_EQ(findings[0].code, FindingCode{MistakeCode{"geometry.no_projection"}});

  // A position that is nowhere in any case (w = 0): its close-up is blank too, which rules out
  // the skipped projection but leaves the other way of drawing nothing a look-alike, not a fact.
  mistakes.submission_images["close-up"] = nothing();
  findings = {geometry_finding()};
  explain_findings(task, nothing_on_screen(), {Term::geometry}, mistakes, findings);
  EXPECT_EQ(findings[0].code, (FindingCode{TermFaultCode{Term::geometry, TermFault::misplaced}}));
  EXPECT_NE(findings[0].hint.find("known mistake geometry.behind_camera,"), std::string::npos)
      << findings[0].hint;
  EXPECT_EQ(findings[0].hint.find("no_projection"), std::string::npos) << findings[0].hint;

  // Drawn in the close-up, but like neither: neither is named nor listed.
  mistakes.submission_images["close-up"] = flat(0.9f);
  mistakes.images[{0, "close-up"}] = nothing();
  findings = {geometry_finding()};
  explain_findings(task, nothing_on_screen(), {Term::geometry}, mistakes, findings);
  EXPECT_EQ(findings[0].code, (FindingCode{TermFaultCode{Term::geometry, TermFault::misplaced}}));
  EXPECT_EQ(findings[0].hint.find("known mistake"), std::string::npos) << findings[0].hint;
}

// A family of words (which light scales the emission, say): each word is judged, and the one
// whose renders agree is named, its label in the message.
TEST(Diagnose, NamesTheWordOfAFamilyThatAgrees) {
  spec::Task task = task_with_mistakes();
  spec::Mistake family = mistake("diffuse.scaled_by_light", {Term::diffuse});
  family.message = "The diffuse term is scaled by {value}.";
  family.parameter = spec::MistakeParameter{"LIGHT", {"uLightA", "uLightB"}, {"the light A", "the light B"}, false, 0, 0, {}};
  task.mistakes.push_back(family);
  FakeMistakes mistakes;
  mistakes.families[2] = [](const std::string& value, const plan::Pass&) {
    return flat(value == "uLightB" ? 0.3f : 0.6f);
  };
  std::vector<Finding> findings{diffuse_finding()};
  explain_findings(task, submission(0.3f, 0.3f), {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, FindingCode{MistakeCode{"diffuse.scaled_by_light"}});
  EXPECT_EQ(findings[0].message, "The diffuse term is scaled by the light B. It shows most in scene square/key.");
  EXPECT_EQ(findings[0].mistake_parameter, "LIGHT");
  EXPECT_EQ(findings[0].mistake_value, "uLightB");
}

// A number is fitted anywhere in its range, not only at its listed values: a student's 7.3 where
// the library lists 1 and 57.3 is found, and named with the value that fits.
TEST(Diagnose, FitsANumericParameterBetweenItsListedValues) {
  spec::Task task = task_with_mistakes();
  spec::Mistake family = mistake("diffuse.unit", {Term::diffuse});
  family.parameter = spec::MistakeParameter{"UNIT", {"1.0", "57.3"}, {}, true, 0.5, 100, {}};
  task.mistakes.push_back(family);
  FakeMistakes mistakes;
  mistakes.families[2] = [](const std::string& value, const plan::Pass&) {
    return flat(0.05f * std::strtof(value.c_str(), nullptr));
  };
  const std::vector<SetupRenders> renders = submission(0.05f * 7.3f, 0.4f);
  const std::optional<std::string> fitted = fit_parameter(task, renders, mistakes, 2);
  ASSERT_TRUE(fitted);
  EXPECT_NEAR(std::strtod(fitted->c_str(), nullptr), 7.3, 0.05);
  std::vector<Finding> findings{diffuse_finding()};
  explain_findings(task, renders, {Term::diffuse}, mistakes, findings);
  EXPECT_EQ(findings[0].code, FindingCode{MistakeCode{"diffuse.unit"}});
  EXPECT_NEAR(std::strtod(findings[0].mistake_value.c_str(), nullptr), 7.3, 0.05);
  // Outside the range, nothing fits within tolerance and nothing is named.
  std::vector<Finding> far{diffuse_finding()};
  explain_findings(task, submission(0.001f, 0.4f), {Term::diffuse}, mistakes, far);
  EXPECT_EQ(explaining_mistake(far[0]), nullptr);
}

// Without a numeric parameter there is nothing to fit.
TEST(Diagnose, FitsNothingWithoutANumericParameter) {
  const spec::Task task = task_with_mistakes();
  FakeMistakes mistakes;
  EXPECT_FALSE(fit_parameter(task, submission(0.25f, 0.4f), mistakes, 0));
  EXPECT_TRUE(mistakes.asked.empty());
}

}  // namespace
}  // namespace grader::judge
