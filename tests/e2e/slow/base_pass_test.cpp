// The ways of telling terms apart agree: judging every term on its own render, with the other
// terms switched off (docs/judging.md section 2); judging the diffuse term as one that no uniform
// switches off, the others on their renders less its render (section 13), as the lecture's style
// needs; and judging the ambient, diffuse and specular terms all as held in the shader, their
// render split by moving the light and the eye (section 13), as the slides' shader verbatim
// needs. On each shipped task where they apply, every sample and every library mistake is graded
// each way; one test per task, so that ctest spreads them over the cores.
#include <algorithm>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "checks/samples.h"
#include "grader/grader.h"
#include "session/session.h"

namespace grader {
namespace {

std::string statuses(const Report& report) {
  std::string out = verdict_name(report.verdict);
  for (const TermReport& t : report.terms)
    out += std::string(" ") + spec::term_name(t.term) + "=" +
           (t.status == TermStatus::ok ? "ok" : t.status == TermStatus::wrong ? "wrong" : "untested");
  return out;
}

// The shipped tasks where the ways apply: every term switched by a uniform, diffuse judged beside
// other terms, lit by lights the grader can move.
bool compared(const spec::Task& task) {
  return task.judged(spec::Term::diffuse) && spec::unswitched_terms(task).empty() && !task.model.headlight;
}

const std::vector<std::string> kTasks = {"blinn",  "diffuse", "emission", "flat",
                                         "gouraud", "phong",  "point",   "spot", "textbook-ads"};

TEST(BasePass, EveryTaskWhereTheWaysApplyIsCompared) {
  std::vector<std::string> found;
  for (const std::string& name : list_tasks()) {
    auto task = load_task(name);
    ASSERT_TRUE(task.has_value()) << format_problem(task.error());
    if (compared(*task)) found.push_back(name);
  }
  EXPECT_EQ(found, kTasks);
}

struct Graded {
  std::vector<std::string> labels, verdicts;
};

// Every sample (or, without `all_samples`, those the library does not cover: not mistake-*) and
// every library mistake of `name`, graded under `task`. One session at a time: each has its own
// GL context.
Graded grade(const std::string& name, const spec::Task& task, bool all_samples) {
  Graded out;
  auto samples = runner::find_samples(runner::default_samples_root());
  EXPECT_TRUE(samples.has_value()) << format_problem(samples.error());
  if (!samples) return out;
  std::vector<std::string> folders;
  for (const runner::Sample& s : *samples)
    if (s.task == name && (all_samples || !s.name.starts_with("mistake-"))) {
      out.labels.push_back(name + "/" + s.name);
      folders.push_back(s.folder);
    }
  for (const spec::Mistake& m : task.mistakes) {
    out.labels.push_back(name + "/mistakes/" + m.name);
    folders.push_back(m.folder);
  }
  auto session = runner::Session::open(task, CheckOptions{});
  EXPECT_TRUE(session.has_value()) << name;
  if (!session) return out;
  for (const std::string& folder : folders) {
    Submission submission;
    submission.folder = folder;
    out.verdicts.push_back(statuses((*session)->check(submission)));
  }
  return out;
}

// label -> "one  vs  other", where the two gradings differ (`other` may hold fewer labels).
std::map<std::string, std::string> differences(const Graded& one, const Graded& other) {
  std::map<std::string, std::string> out;
  std::map<std::string, std::string> by_label;
  for (std::size_t i = 0; i < one.labels.size() && i < one.verdicts.size(); ++i)
    by_label[one.labels[i]] = one.verdicts[i];
  for (std::size_t i = 0; i < other.labels.size() && i < other.verdicts.size(); ++i) {
    const std::string& first = by_label[other.labels[i]];
    if (first != other.verdicts[i]) out[other.labels[i]] = first + "  vs  " + other.verdicts[i];
  }
  return out;
}

std::string listed(const std::map<std::string, std::string>& d) {
  std::string out;
  for (const auto& [label, what] : d) out += label + ": " + what + "\n";
  return out;
}

class BasePassTask : public ::testing::TestWithParam<std::string> {};

TEST_P(BasePassTask, TheWaysOfTellingTermsApartGiveTheVerdictsOfIsolation) {
  const std::string name = GetParam();
  auto task = load_task(name);
  ASSERT_TRUE(task.has_value()) << format_problem(task.error());
  ASSERT_TRUE(compared(*task));
  // With GRADER_BASE_PASS_ALL=1 the held split grades every sample too (366 submissions of the
  // eight tasks, about 3 minutes on 2 cores); by default the library mistakes and the samples
  // the library does not cover (the correct ones, the compile errors, ...).
  const bool all = std::getenv("GRADER_BASE_PASS_ALL") != nullptr;
  const Graded isolated = grade(name, *task, true);
  EXPECT_GE(isolated.verdicts.size(), 18u);

  // Diffuse as the one term no uniform switches off: the same verdicts and statuses but for one.
  spec::Task based = *task;
  based.judge_as_unswitched = {spec::Term::diffuse};
  const std::map<std::string, std::string> diffuse = differences(isolated, grade(name, based, true));
  // A highlight built from uKd and uLightSpecular: isolation shows it in no render of one term
  // (every term right alone, both wrong together); with uKd always on it shows in the specular
  // render, the term whose light it uses, and the diffuse term is right, as it is.
  std::map<std::string, std::string> expected;
  if (name == "phong")
    expected = {{"phong/mistake-dark-side-highlight-from-kd",
                 "fail geometry=ok ambient=ok diffuse=wrong specular=wrong  vs  fail geometry=ok ambient=ok "
                 "diffuse=ok specular=wrong"}};
  EXPECT_EQ(diffuse, expected) << listed(diffuse);

  // Every term held: told apart by what each depends on, so a mistake that changes that (a
  // diffuse term lit from a fixed direction, which does not change with the light; a
  // light-dependent ambient term; a held ambient term that reads the emission's switch) is
  // blamed on a neighbouring term as well (docs/judging.md section 13). How many of each task's
  // differ, at most (all samples: 15 of 366 when this was written); the verdict never changes.
  // phong's second is specular.shininess_hardcoded: a highlight of another exponent leaves a
  // little of itself in the held diffuse part, of one sign over the whole term, which the bias
  // rule (docs/judging.md section 5) sees there.
  spec::Task held = *task;
  for (spec::Term term : {spec::Term::ambient, spec::Term::diffuse, spec::Term::specular})
    if (task->judged(term)) held.judge_as_unswitched.push_back(term);
  ASSERT_TRUE(spec::check_unswitched(held).has_value()) << spec::check_unswitched(held).error().message;
  const std::map<std::string, std::size_t> most = {{"blinn", 1}, {"diffuse", 1}, {"emission", 3}, {"flat", 1},
                                                   {"gouraud", 0}, {"phong", 2}, {"point", 1}, {"spot", 1},
                                                   {"textbook-ads", 0}};
  const Graded split_graded = grade(name, held, all);
  const std::map<std::string, std::string> split = differences(isolated, split_graded);
  if (!all) {
    EXPECT_LE(split.size(), most.at(name)) << listed(split);
  }
  for (const auto& [label, what] : split) {
    const std::string before = what.substr(0, what.find(' '));
    const std::string after = what.substr(what.find("  vs  ") + 6);
    EXPECT_EQ(before, after.substr(0, after.find(' '))) << label << ": " << what;
  }
  std::printf("%s: %zu of %zu differ with every term held\n%s", name.c_str(), split.size(),
              split_graded.verdicts.size(), listed(split).c_str());
}

INSTANTIATE_TEST_SUITE_P(Shipped, BasePassTask, ::testing::ValuesIn(kTasks),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           std::string name = param.param;  // a test's name has no '-'
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace grader
