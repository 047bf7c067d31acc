// Restricting a task to some of its scenes (`grader verify --scenes`).
#include <algorithm>

#include "spec/task.h"

namespace grader::spec {

Result<Task> only_scenes(const Task& task, const std::vector<std::string>& wanted) {
  Task out = task;
  out.scenes.clear();
  std::vector<bool> used(wanted.size(), false);
  for (const Scene& scene : task.scenes) {
    Scene kept = scene;
    kept.lights.clear();
    for (const std::string& light : scene.lights) {
      for (std::size_t w = 0; w < wanted.size(); ++w) {
        if (wanted[w] != scene.name && wanted[w] != setup_label(SetupName{scene.name, light})) continue;
        used[w] = true;
        if (std::find(kept.lights.begin(), kept.lights.end(), light) == kept.lights.end())
          kept.lights.push_back(light);
      }
    }
    if (!kept.lights.empty()) out.scenes.push_back(std::move(kept));
  }
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    if (used[w]) continue;
    // Built member by member: a braced temporary here makes GCC 12 at -O3 warn falsely
    // (-Wmaybe-uninitialized).
    Problem problem;
    problem.where.file = task.spec_path;
    problem.message = "task " + task.name + " has no scene or scene/light '" + wanted[w] + "'";
    return std::unexpected(std::move(problem));
  }
  return out;
}

}  // namespace grader::spec
