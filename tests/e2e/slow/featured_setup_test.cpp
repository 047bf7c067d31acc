// The setup a report features for a wrong term (its pictures, "it shows most in scene ...") is
// where a person sees the mistake best: for every library mistake of every shipped task, an
// ordinary scene, unless only hard cases (spec::Scene::hard) show it.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "grader/grader.h"
#include "session/session.h"

namespace grader {
namespace {

TEST(FeaturedSetup, IsAnOrdinarySceneUnlessOnlyHardCasesShowTheMistake) {
  std::size_t featured = 0, only_hard = 0;
  for (const std::string& name : list_tasks()) {
    auto task = load_task(name);
    ASSERT_TRUE(task.has_value()) << format_problem(task.error());
    std::set<std::string> hard;
    for (const spec::Scene& scene : task->scenes)
      if (scene.hard) hard.insert(scene.name);
    auto session = runner::Session::open(*task, CheckOptions{});
    ASSERT_TRUE(session.has_value()) << format_problem(session.error());
    for (const spec::Mistake& mistake : task->mistakes) {
      SCOPED_TRACE(task->name + " " + mistake.code);
      const Report report = (*session)->check(Submission{mistake.folder, "", ""});
      for (const TermReport& term : report.terms) {
        if (term.status != TermStatus::wrong) continue;
        bool ordinary_shows = false, featured_shows = false;
        for (const SceneReport& scene : report.scenes) {
          const bool wrong_here =
              std::find(scene.wrong.begin(), scene.wrong.end(), term.term) != scene.wrong.end();
          if (wrong_here && !hard.contains(scene.name.scene)) ordinary_shows = true;
          if (wrong_here && scene.name == term.worst_scene) featured_shows = true;
        }
        SCOPED_TRACE(std::string(spec::term_name(term.term)) + " featured in " +
                     spec::setup_label(term.worst_scene));
        EXPECT_TRUE(featured_shows) << "the featured setup does not show the term wrong";
        if (ordinary_shows)
          EXPECT_FALSE(hard.contains(term.worst_scene.scene))
              << "a hard case featured where an ordinary scene shows it";
        else
          ++only_hard;
        ++featured;
      }
    }
  }
  EXPECT_GT(featured, 300u);  // every library mistake of the ten tasks, each wrong term
  RecordProperty("only_hard_cases_show", static_cast<int>(only_hard));
}

}  // namespace
}  // namespace grader
