// The grader's public API: load a task, check one submission, get a report. It includes only
// public headers (include/grader/); the command-line tool uses it and, for grading a class,
// verify, mutate, merge and bench, the headers of the layers that do those and of console/,
// which prints what they return (README.md, "Architecture").
#pragma once

#include <array>
#include <expected>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "grader/backend.h"
#include "grader/finding.h"
#include "grader/problem.h"
#include "grader/task.h"

namespace grader {

// docs/report.md section 3: "pass", "fail", "compile_error", "link_error", "interface_error",
// "timeout", "crash".
// missing_file: a shader file the task names is not in the submission (nothing was compiled).
enum class Verdict { pass, fail, missing_file, compile_error, link_error, interface_error, timeout, crash };
const char* verdict_name(Verdict verdict);

struct TermReport {
  spec::Term term = spec::Term::geometry;
  TermStatus status = TermStatus::untested;
  double weight = 0;
  std::size_t setups_judged = 0;
  std::size_t setups_wrong = 0;
  spec::SetupName worst_scene;
  double fail_fraction = 0;    // of the object's pixels beyond tolerance, in worst_scene
  float worst_excess = 0;      // how far beyond tolerance the worst pixel is
  std::size_t non_finite = 0;  // NaN or Inf pixels, all setups
  float tolerance = 0;         // absolute, per channel
  float max_fail_fraction = 0;
  TermFault fault = TermFault::wrong;  // how it is wrong, from worst_scene, as its finding says
  std::vector<SetupFigures> setups;    // per setup where it was judged, in the report's order
};

// One scene under one light setup: which terms it found wrong.
struct SceneReport {
  spec::SetupName name;
  std::vector<spec::Term> wrong;
  std::string description;  // spec::describe_setup: the setup in plain words; may be empty
  int resolution = 0;       // the pictures' size in pixels, square (a scene may set its own)
};

// A shader file as the grader read it, so that diagnostics can be shown in place (HTML).
struct SourceFile {
  std::string name;  // as the diagnostics name it
  std::string text;
};

struct Report {
  std::string task;
  std::string submission;                     // the folder, or the two files
  std::vector<std::string> submission_files;  // the two files when given as files; empty for a folder
  // What the task's files hash to (its folder, reference and meshes): the same digest, the same
  // task. For disputes, with the grader's version and the command that grades it again.
  std::string task_digest;
  Verdict verdict = Verdict::fail;
  double score = 0;
  double max_score = 0;
  spec::ScoreRule score_rule;  // the task's: how a wrong term is scored (report/score.h)
  std::vector<TermReport> terms;
  std::vector<SceneReport> scenes;
  std::vector<Finding> findings;
  std::vector<Diagnostic> diagnostics;
  std::string renderer;
  int resolution = 0;
  std::size_t renders = 0;
  double seconds = 0;
  // For the HTML report and PrairieLearn's pictures, not part of the JSON one: the files read,
  // the setups whose images were written beside the report (report/images.h names them), and
  // the (setup, pass) pairs among them whose reference, submission and difference pictures were
  // written, pass by its name ("full", "diffuse", ...).
  std::vector<SourceFile> sources;
  std::vector<spec::SetupName> imaged_setups;
  std::vector<std::pair<spec::SetupName, std::string>> imaged_passes;
};

// A shader handed over in memory, with the name it came with (an upload's file name).
struct InMemoryFile {
  std::string name;
  std::string text;
};

// Where the shaders come from: a folder holding the task's files, two explicit files, or the two
// files in memory (vertex, fragment), when `files` is set: nothing of them is read from disk or
// written to it. Their text is checked as a file's is (size, text only, not empty) and their
// names as untrusted (session/submission_files.h, upload_name).
struct Submission {
  std::string folder;
  std::string vertex_path;
  std::string fragment_path;
  std::optional<std::array<InMemoryFile, 2>> files = std::nullopt;
};

struct CheckOptions {
  engine::Backend backend = engine::Backend::egl;
  int resolution = 0;   // 0: the task's
  std::string out_dir;  // when set, renders are written there
  // Which setups get images in out_dir: every one, or only those the HTML report shows (where
  // each wrong term shows most; one setup when nothing is wrong), as `grade` writes them.
  enum class Images { all, shown } images = Images::all;
  bool exr = false;  // float EXR files as well as the PNGs
  // Where renders of the grader's own programs are kept between runs (session/render_cache.h);
  // empty: not kept. load_task's callers usually pass default_cache_dir().
  std::string cache_dir;
  // Judge each setup on a thread of its own while the next setup is drawn: one check's time less
  // most of its judging where a core is to spare. Off where every core already runs a worker
  // (`grade` with as many workers as cores), where it only adds contention. Same verdicts.
  bool parallel_judging = true;
};

// $GRADER_CACHE_DIR, else $XDG_CACHE_HOME/shader-grader, else ~/.cache/shader-grader.
std::string default_cache_dir();

// A task folder, a task.toml, or the name of a folder under the tasks directory.
Result<spec::Task> load_task(const std::string& name_or_path);
// Where task names are looked up: $GRADER_TASKS, ./tasks, then the source tree's tasks/.
std::vector<std::string> task_search_path();
// The names of the tasks in the first folder of the search path that exists, sorted.
std::vector<std::string> list_tasks();

// Grades one submission. `on_ready`, when given, is called once the grading session is open (GL
// context, reference renders): what follows is the submission's own time.
// An error (exit 2) says the grader could not do its job: the task or its reference is broken,
// or there is no rendering backend. Everything the student causes is in the Report instead.
// `on_warning`, when given, hears of a task whose reference disagrees with its own declared
// [model] (declared_model_warning): grading goes on, but the task may be wrong.
Result<Report> check(const spec::Task& task, const Submission& submission, const CheckOptions& options,
                     const std::function<void()>& on_ready = {},
                     const std::function<void(const std::string&)>& on_warning = {});

// What check's on_warning hears, for a whole class before it is graded: empty when the task's
// reference agrees with the CPU evaluation of its [model] in every setup.
Result<std::string> reference_warning(const spec::Task& task, const CheckOptions& options);

}  // namespace grader
