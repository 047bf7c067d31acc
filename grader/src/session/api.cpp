// The public API (grader/grader.h) over the session.
#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "core/install_paths.h"
#include "grader/grader.h"
#include "session/model_fit.h"
#include "session/render_cache.h"
#include "session/session.h"

namespace grader {

namespace fs = std::filesystem;

std::vector<std::string> task_search_path() {
  std::vector<std::string> path;
  if (const char* env = std::getenv("GRADER_TASKS"); env && *env) path.emplace_back(env);
  path.emplace_back("tasks");
  path.emplace_back((data_dir() / "tasks").string());
  return path;
}

std::string default_cache_dir() { return runner::RenderCache::default_dir(); }

std::vector<std::string> list_tasks() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const std::string& dir : task_search_path()) {
    if (!fs::is_directory(dir, ec)) continue;
    // Every place in order: a task found earlier hides one of its name found later, as
    // load_task finds it, but a folder that holds some tasks hides none of the others.
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (fs::exists(entry.path() / "task.toml", ec) &&
          std::find(names.begin(), names.end(), name) == names.end())
        names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

Result<spec::Task> load_task(const std::string& name_or_path) {
  std::error_code ec;
  const fs::path given(name_or_path);
  // A path that names something: the task file itself (spec::load_task says what is wrong
  // with it when it is a pipe, a device or a folder), or a folder that holds one.
  if (fs::exists(given, ec) && !fs::is_directory(given, ec)) return spec::load_task(given.string());
  if (fs::is_directory(given, ec) && fs::exists(given / "task.toml", ec))
    return spec::load_task((given / "task.toml").string());
  const bool plain_name =
      given.filename() == given && !name_or_path.empty() && name_or_path != "." && name_or_path != "..";
  if (plain_name) {
    for (const std::string& dir : task_search_path()) {
      const fs::path candidate = fs::path(dir) / name_or_path / "task.toml";
      if (fs::exists(candidate, ec)) return spec::load_task(candidate.string());
    }
  }
  std::string searched;
  for (const std::string& dir : task_search_path()) searched += (searched.empty() ? "" : ", ") + dir;
  return fail({name_or_path, 0, 0},
              "no such task: give a task folder, its task.toml, or the name of a folder under " + searched);
}

Result<Report> check(const spec::Task& task, const Submission& submission, const CheckOptions& options,
                     const std::function<void()>& on_ready,
                     const std::function<void(const std::string&)>& on_warning) {
  auto session = runner::Session::open(task, options);
  if (!session) return std::unexpected(session.error());
  if (on_warning)
    if (Result<std::string> warning = runner::declared_model_warning(task, **session); warning && !warning->empty())
      on_warning(*warning);
  if (on_ready) on_ready();
  return (*session)->check(submission);
}

Result<std::string> reference_warning(const spec::Task& task, const CheckOptions& options) {
  auto session = runner::Session::open(task, options);
  if (!session) return std::unexpected(session.error());
  return runner::declared_model_warning(task, **session);
}

}  // namespace grader
