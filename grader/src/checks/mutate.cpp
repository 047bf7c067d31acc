#include "checks/mutate.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>

#include "classroom/bulk.h"
#include "plan/plan.h"
#include "report/names.h"
#include "session/submission_files.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

spec::Scene standard_scene(const std::string& name, spec::MeshSpec mesh) {
  spec::Scene scene;
  scene.name = name;
  scene.mesh = std::move(mesh);
  scene.material.ka = {0.3f, 0.2f, 0.2f};
  scene.material.kd = {0.5f, 0.6f, 0.7f};
  scene.material.ks = {0.7f, 0.7f, 0.6f};
  scene.material.ke = {0.1f, 0.05f, 0.0f};
  scene.material.shininess = 16.0f;
  return scene;
}

}  // namespace

spec::Task battery_task(const spec::Task& task, bool strict) {
  spec::Task battery = task;
  if (strict) {
    auto floor = [](spec::Tolerance& t) {
      t.absolute = spec::kQuantizationFloor;
      t.sensitivity = 0.0f;
      t.max_fail_fraction = 0.0f;
    };
    floor(battery.tolerance);
    for (spec::JudgedTerm& judged : battery.terms) floor(judged.tolerance);
  }
  battery.scenes.clear();
  battery.mistakes.clear();
  battery.resolution = std::min(task.resolution, 96);
  spec::MeshSpec sphere;
  sphere.shape = "sphere";
  spec::MeshSpec coarse = sphere;
  coarse.slices = 8;
  coarse.stacks = 6;
  spec::MeshSpec torus;
  torus.shape = "torus";
  torus.major = 0.75f;
  torus.minor = 0.35f;
  spec::MeshSpec plane;
  plane.shape = "plane";
  plane.divisions = 1;
  std::vector<spec::Scene> scenes = {
      standard_scene("battery-sphere", sphere), standard_scene("battery-ellipsoid", sphere),
      standard_scene("battery-coarse-sphere", coarse), standard_scene("battery-torus", torus),
      standard_scene("battery-perspective-plane", plane)};
  scenes[0].model.rotate_degrees = {20.0f, 35.0f, 0.0f};
  scenes[1].model.scale = {1.6f, 0.6f, 1.0f};
  scenes[1].model.rotate_degrees = {0.0f, 0.0f, 30.0f};
  scenes[2].model.rotate_degrees = {10.0f, 20.0f, 0.0f};
  scenes[3].model.rotate_degrees = {30.0f, 0.0f, 15.0f};
  scenes[3].camera.eye = {0.0f, 2.2f, 3.2f};
  scenes[4].camera.eye = {0.0f, -1.8f, 0.45f};
  scenes[4].camera.target = {0.0f, 0.2f, 0.0f};
  // The task's own style: in a task with an object colour (the lecture's), a strength that every
  // scene gives grey (a float uniform may carry it) is grey here too; a constant of the shader
  // keeps its value; the object's colour is the task's.
  const spec::Material& first = task.scenes.front().material;
  const bool strengths = task.interface.find(spec::Role::object_colour) != nullptr ||
                         task.interface.constant(spec::Role::object_colour);
  for (spec::Scene& scene : scenes) {
    spec::Material& m = scene.material;
    for (auto [role, value] : {std::pair{spec::Role::ka, &m.ka}, std::pair{spec::Role::kd, &m.kd},
                               std::pair{spec::Role::ks, &m.ks}, std::pair{spec::Role::ke, &m.ke}}) {
      if (task.interface.constant(role)) *value = *spec::material_value(first, role);
      else if (strengths && spec::check_grey(task, role))
        *value = glm::vec3((value->x + value->y + value->z) / 3.0f);
    }
    if (task.interface.constant(spec::Role::shininess)) m.shininess = first.shininess;
    m.colour = first.colour;
    for (const spec::LightSetup& light : task.lights) scene.lights.push_back(light.name);
    battery.scenes.push_back(std::move(scene));
  }
  return battery;
}

namespace {

// Grades the mutants `which` of `mutants` as a class (classroom/bulk.h): each in its own folder
// m<index>, graded by `grade`'s worker processes, so they compile in parallel and one that
// loops or crashes costs only itself. Returns each one's result, by index.
Result<std::map<std::size_t, StudentResult>> grade_mutants(const spec::Task& task,
                                                           const std::vector<frontend::Mutant>& mutants,
                                                           const std::vector<std::size_t>& which,
                                                           const MutateOptions& options, const fs::path& work,
                                                           const std::string& round) {
  const fs::path root = work / (round + "-class");
  std::error_code ec;
  fs::create_directories(root, ec);
  if (ec) return fail(root.string() + ": cannot make the folder: " + ec.message());
  std::map<std::string, std::size_t> index_of;  // by folder name
  char name[32];
  for (std::size_t index : which) {
    std::snprintf(name, sizeof name, "m%05zu", index);
    index_of[name] = index;
    fs::create_directories(root / name, ec);
    std::ofstream(root / name / task.vertex_file) << mutants[index].vertex;
    std::ofstream(root / name / task.fragment_file) << mutants[index].fragment;
  }
  GradeOptions grade;
  grade.check = options.check;
  grade.out_dir = (work / (round + "-reports")).string();
  grade.workers = options.workers;
  grade.timeout_seconds = options.timeout_seconds;
  grade.html = false;
  auto results = grade_class(task, root.string(), grade, {}, nullptr);
  if (!results) return std::unexpected(results.error());
  std::map<std::size_t, StudentResult> by_index;
  for (StudentResult& r : *results)
    if (auto found = index_of.find(r.student); found != index_of.end())
      by_index.emplace(found->second, std::move(r));
  if (by_index.size() != which.size())
    return fail("the grading of the mutants (" + round + ") left some ungraded");
  return by_index;
}

}  // namespace

namespace {

// The rounds of mutate_task over the mutants of one task, graded in `work`.
class MutationRounds {
 public:
  MutationRounds(const spec::Task& task, const std::vector<frontend::Mutant>& mutants, const MutateOptions& options,
                 fs::path work, const std::function<void(const MutantOutcome&)>& on_mutant, MutationRun& run)
      : task_(task), mutants_(mutants), options_(options), work_(std::move(work)), on_mutant_(on_mutant), run_(run) {}

  // Every mutant on the task's scenes: killed, timed out or invalid, or a survivor (returned).
  Result<std::vector<std::size_t>> on_the_task() {
    std::set<std::string> library;
    for (const spec::Mistake& m : task_.mistakes) library.insert(m.code);
    std::vector<std::size_t> all(mutants_.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    const auto round = std::chrono::steady_clock::now();
    auto graded = grade_mutants(task_, mutants_, all, options_, work_, "task");
    run_.figures.task = seconds_since(round);
    if (!graded) return std::unexpected(graded.error());
    std::vector<std::size_t> survivors;
    for (std::size_t i = 0; i < mutants_.size(); ++i) {
      const StudentResult& result = graded->at(i);
      MutantOutcome outcome;
      outcome.mutant = mutants_[i];
      outcome.verdict = result.verdict;
      outcome.wrong.insert(result.wrong.begin(), result.wrong.end());
      for (const FindingCode& code : result.codes)
        if (const auto* mistake = std::get_if<MistakeCode>(&code); mistake && library.contains(mistake->code))
          outcome.named.insert(mistake->code);
      outcome.seconds = result.seconds;
      if (outcome.verdict == Verdict::timeout) {
        // Its report is the unfinished one, with no time of its own: it took the limit.
        outcome.fate = MutantFate::timed_out;
        outcome.seconds = options_.timeout_seconds;
      } else if (outcome.verdict == Verdict::fail || outcome.verdict == Verdict::crash) {
        outcome.fate = MutantFate::killed;
      } else if (outcome.verdict != Verdict::pass) {
        outcome.fate = MutantFate::invalid;
      } else {
        survivors.push_back(i);
      }
      if (on_mutant_ && outcome.verdict != Verdict::pass) on_mutant_(outcome);
      run_.mutants.push_back(std::move(outcome));
    }
    return survivors;
  }

  // The survivors on the battery: a blind spot where one fails there (with the battery's first
  // setup that shows it), else returned to be graded at the tolerance's floor.
  Result<std::vector<std::size_t>> on_the_battery(const std::vector<std::size_t>& survivors) {
    std::vector<std::size_t> passing;
    if (survivors.empty()) return passing;
    const spec::Task battery = battery_task(task_);
    run_.figures.battery_setups = plan::setups(battery, battery.resolution, battery.resolution).size();
    const auto round = std::chrono::steady_clock::now();
    auto again = grade_mutants(battery, mutants_, survivors, options_, work_, "battery");
    run_.figures.battery = seconds_since(round);
    if (!again) return std::unexpected(again.error());
    for (std::size_t index : survivors) {
      MutantOutcome& outcome = run_.mutants[index];
      const StudentResult& result = again->at(index);
      outcome.seconds += result.seconds;
      if (result.verdict == Verdict::pass) {
        passing.push_back(index);
        continue;
      }
      outcome.fate = MutantFate::blind_spot;
      // The first setup where some term is wrong, in the report's order (by label).
      if (!result.wrong_setups.empty()) outcome.killer = result.wrong_setups.front();
      if (on_mutant_) on_mutant_(outcome);
    }
    return passing;
  }

  // Those that pass the battery, on it at the tolerance's floor: equivalent or below tolerance.
  Result<void> at_the_floor(const std::vector<std::size_t>& passing) {
    if (passing.empty()) return {};
    const auto round = std::chrono::steady_clock::now();
    auto strict = grade_mutants(battery_task(task_, true), mutants_, passing, options_, work_, "strict");
    run_.figures.strict = seconds_since(round);
    if (!strict) return std::unexpected(strict.error());
    for (std::size_t index : passing) {
      MutantOutcome& outcome = run_.mutants[index];
      const StudentResult& result = strict->at(index);
      outcome.seconds += result.seconds;
      outcome.fate = result.verdict == Verdict::pass ? MutantFate::equivalent : MutantFate::below_tolerance;
      if (on_mutant_) on_mutant_(outcome);
    }
    return {};
  }

 private:
  const spec::Task& task_;
  const std::vector<frontend::Mutant>& mutants_;
  const MutateOptions& options_;
  const fs::path work_;
  const std::function<void(const MutantOutcome&)>& on_mutant_;
  MutationRun& run_;
};

}  // namespace

Result<MutationRun> mutate_task(const spec::Task& task, const MutateOptions& options,
                                const std::function<void(const MutantOutcome&)>& on_mutant) {
  const auto start = std::chrono::steady_clock::now();
  auto sources = read_reference(task);
  if (!sources) return std::unexpected(sources.error());
  const std::vector<frontend::Mutant> mutants = frontend::generate_mutants(
      {task.vertex_file, (*sources)[0]}, {task.fragment_file, (*sources)[1]}, task.interface);
  MutationRun run;
  run.task = task.name;
  run.figures.generate = seconds_since(start);
  char pattern[] = "/tmp/grader-mutants-XXXXXX";
  if (::mkdtemp(pattern) == nullptr) return fail("cannot make a folder for the mutants under /tmp");
  const fs::path work(pattern);
  struct Cleanup {
    fs::path folder;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(folder, ec);
    }
  } cleanup{work};
  MutationRounds rounds(task, mutants, options, work, on_mutant, run);
  auto survivors = rounds.on_the_task();
  if (!survivors) return std::unexpected(survivors.error());
  auto passing = rounds.on_the_battery(*survivors);
  if (!passing) return std::unexpected(passing.error());
  if (auto floored = rounds.at_the_floor(*passing); !floored) return std::unexpected(floored.error());
  run.figures.seconds = seconds_since(start);
  return run;
}

Result<std::vector<std::string>> write_library_drafts(const spec::Task& task, const MutationRun& run,
                                                      const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return fail(dir + ": cannot make the folder: " + ec.message());
  std::vector<std::string> written;
  for (const MutantOutcome& o : run.mutants) {
    if (o.fate != MutantFate::killed || !o.named.empty() || o.wrong.empty()) continue;
    const std::string op = frontend::operator_name(o.mutant.op);
    const std::string base =
        op + "-" + (o.mutant.stage == 0 ? "vertex" : "fragment") + "-" + std::to_string(o.mutant.line);
    fs::path folder = fs::path(dir) / base;
    for (int n = 2; fs::exists(folder, ec); ++n) folder = fs::path(dir) / (base + "-" + std::to_string(n));
    if (!fs::create_directory(folder, ec) || ec) return fail(folder.string() + ": cannot make the folder");
    // The first wrong term names the code; geometry only when nothing else is wrong.
    spec::Term first = *o.wrong.begin();
    for (spec::Term t : o.wrong)
      if (t != spec::Term::geometry) {
        first = t;
        break;
      }
    std::string terms;
    for (spec::Term t : o.wrong)
      terms += (terms.empty() ? "\"" : ", \"") + std::string(spec::term_name(t)) + "\"";
    std::string toml =
        "# A draft made by `grader mutate " + task.name + "` from the reference: " + o.mutant.description() +
        "\n# The renders show these terms wrong. Check the code, write the message and the hint\n"
        "# (the task reader refuses them empty), then move the folder into the task's mistakes/.\n";
    toml += "code = \"" + std::string(spec::term_name(first)) + "." + op + "\"\n";
    toml += "terms = [" + terms + "]\n";
    toml += "message = \"\"\nhint = \"\"\n";
    const std::pair<std::string, std::string> files[] = {
        {task.vertex_file, o.mutant.vertex}, {task.fragment_file, o.mutant.fragment}, {"mistake.toml", toml}};
    for (const auto& [name, text] : files) {
      std::ofstream out(folder / name);
      out << text;
      if (!out) return fail((folder / name).string() + ": cannot write the file");
    }
    written.push_back(folder.string());
  }
  return written;
}

}  // namespace grader::runner
