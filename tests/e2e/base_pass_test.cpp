// The two ways of telling terms apart agree: judging every term on its own render, with the other
// terms switched off (docs/judging.md section 2), and judging the diffuse term as one that no
// uniform switches off, the others on their renders less its render (section 13), as the
// lecture's style needs. On the shipped tasks, where both apply, every sample and every library
// mistake gets the same verdict and the same status of every term both ways, but for the one
// difference listed here with its reason.
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "grader/grader.h"
#include "runner/samples.h"
#include "runner/session.h"

namespace grader {
namespace {

namespace fs = std::filesystem;

std::string statuses(const Report& report) {
  std::string out = verdict_name(report.verdict);
  for (const TermReport& t : report.terms)
    out += std::string(" ") + spec::term_name(t.term) + "=" +
           (t.status == TermStatus::ok ? "ok" : t.status == TermStatus::wrong ? "wrong" : "untested");
  return out;
}

TEST(BasePass, JudgingDiffuseAsTheUnswitchedTermGivesTheVerdictsOfIsolation) {
  auto samples = runner::find_samples(runner::default_samples_root());
  ASSERT_TRUE(samples.has_value()) << format_problem(samples.error());
  std::size_t compared = 0;
  std::map<std::string, std::string> differences;
  for (const std::string& name : list_tasks()) {
    auto task = load_task(name);
    ASSERT_TRUE(task.has_value()) << format_problem(task.error());
    if (!task->judged(spec::Term::diffuse) || spec::unswitched_term(*task) || task->model.headlight) continue;
    spec::Task based = *task;
    based.judge_as_unswitched = spec::Term::diffuse;
    std::vector<std::pair<std::string, std::string>> folders;  // label, folder
    for (const runner::Sample& s : *samples)
      if (s.task == name) folders.emplace_back(name + "/" + s.name, s.folder);
    for (const spec::Mistake& m : task->mistakes) folders.emplace_back(name + "/mistakes/" + m.name, m.folder);
    // One session at a time: each has its own GL context.
    auto grade_all = [&](const spec::Task& t) {
      std::vector<std::string> out;
      auto session = runner::Session::open(t, CheckOptions{});
      EXPECT_TRUE(session.has_value()) << name;
      if (!session) return out;
      for (const auto& [label, folder] : folders) {
        Submission submission;
        submission.folder = folder;
        out.push_back(statuses((*session)->check(submission)));
      }
      return out;
    };
    const std::vector<std::string> one = grade_all(*task), other = grade_all(based);
    ASSERT_EQ(one.size(), other.size());
    for (std::size_t i = 0; i < folders.size(); ++i) {
      ++compared;
      if (one[i] != other[i]) differences[folders[i].first] = one[i] + "  vs  " + other[i];
    }
  }
  EXPECT_GT(compared, 350u);
  // A highlight built from uKd and uLightSpecular: isolation shows it in no render of one term
  // (every term right alone, both wrong together); with uKd always on it shows in the specular
  // render, the term whose light it uses, and the diffuse term is right, as it is.
  const std::map<std::string, std::string> expected = {
      {"phong/mistake-dark-side-highlight-from-kd",
       "fail geometry=ok ambient=ok diffuse=wrong specular=wrong  vs  fail geometry=ok ambient=ok diffuse=ok "
       "specular=wrong"}};
  std::string listed;
  for (const auto& [label, what] : differences) listed += label + ": " + what + "\n";
  EXPECT_EQ(differences, expected) << differences.size() << " of " << compared << " differ:\n" << listed;
}

}  // namespace
}  // namespace grader
