// The command-line tool: argument parsing and exit codes only (CONTRACT.md section 3).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>

#include <CLI/CLI.hpp>

#include "grader/grader.h"
#include "report/json.h"
#include "report/text.h"
#include "runner/samples.h"
#include "runner/verify.h"

namespace {

namespace fs = std::filesystem;

constexpr int kPass = 0, kFail = 1, kGraderError = 2;

int grader_error(const std::string& message) {
  std::cerr << "grader: " << message << "\n";
  return kGraderError;
}

int run_check(const std::string& task_name, const std::string& folder, const std::string& vertex,
              const std::string& fragment, const std::string& json_path, const std::string& out_dir,
              const std::string& backend_name, int resolution, bool quiet) {
  auto task = grader::load_task(task_name);
  if (!task) return grader_error(grader::format_problem(task.error()));
  auto backend = grader::engine::parse_backend(backend_name);
  if (!backend) return grader_error(backend.error());
  grader::Submission submission;
  if (!folder.empty()) {
    if (!vertex.empty() || !fragment.empty())
      return grader_error("give either a SUBMISSION folder or --vert and --frag, not both");
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) return grader_error("the submission folder '" + folder + "' does not exist");
    submission.folder = folder;
  } else {
    if (vertex.empty() || fragment.empty())
      return grader_error("give a SUBMISSION folder, or both --vert FILE and --frag FILE");
    submission.vertex_path = vertex;
    submission.fragment_path = fragment;
  }
  grader::CheckOptions options;
  options.backend = *backend;
  options.resolution = resolution;
  options.out_dir = out_dir;
  auto report = grader::check(*task, submission, options);
  if (!report) return grader_error(report.error().message);

  const std::string json = grader::report::to_json(*report).dump(2) + "\n";
  if (!json_path.empty()) {
    if (json_path == "-") std::cout << json;
    else if (std::string e = grader::report::write_file_atomically(json_path, json); !e.empty())
      return grader_error(e);
  }
  if (!out_dir.empty())
    if (std::string e = grader::report::write_file_atomically((fs::path(out_dir) / "report.json").string(), json); !e.empty())
      return grader_error(e);
  if (!quiet && json_path != "-") std::cout << grader::report::summary(*report, isatty(STDOUT_FILENO) != 0);
  return report->verdict == grader::Verdict::pass ? kPass : kFail;
}

std::string join(const std::set<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ",") + item;
  return "[" + out + "]";
}

int run_verify(std::vector<std::string> tasks, const std::string& samples_root,
               const std::string& backend_name, bool colour) {
  auto backend = grader::engine::parse_backend(backend_name);
  if (!backend) return grader_error(backend.error());
  if (tasks.empty()) tasks = grader::list_tasks();
  if (tasks.empty()) return grader_error("no tasks found");
  auto samples = grader::runner::find_samples(samples_root);
  if (!samples) return grader_error(grader::format_problem(samples.error()));
  auto paint = [&](const char* code, const std::string& text) {
    return colour ? std::string("\033[") + code + "m" + text + "\033[0m" : text;
  };
  grader::CheckOptions options;
  options.backend = *backend;
  std::size_t total = 0, mismatched = 0;
  for (const std::string& name : tasks) {
    auto task = grader::load_task(name);
    if (!task) return grader_error(grader::format_problem(task.error()));
    std::cout << "task " << task->name << "\n";
    auto verified = grader::runner::verify_task(*task, *samples, options, [&](const grader::runner::VerifyRow& row) {
      ++total;
      if (!row.outcome.matches) ++mismatched;
      char line[512];
      std::snprintf(line, sizeof line, "  %-44s %-16s %-22s %6.0f ms", row.sample.name.c_str(),
                    row.outcome.got_verdict.c_str(), join(row.outcome.got_wrong).c_str(), row.seconds * 1000);
      std::cout << (row.outcome.matches ? paint("32", "ok  ") : paint("31;1", "BAD ")) << line;
      if (!row.outcome.matches)
        std::cout << "  (expected " << row.sample.verdict << " " << join(row.sample.wrong) << ")";
      std::cout << "\n" << std::flush;
    });
    if (!verified) return grader_error(verified.error().message);
  }
  std::cout << (total - mismatched) << " passed, " << mismatched << " failed\n";
  return mismatched == 0 ? kPass : kFail;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Grades GLSL lighting assignments term by term."};
  app.require_subcommand(1);

  std::string task, folder, vertex, fragment, json_path, out_dir, backend = "egl";
  int resolution = 0;
  bool quiet = false;
  CLI::App* check = app.add_subcommand("check", "Grade one submission.");
  check->add_option("TASK", task, "task folder, or the name of one under tasks/")->required();
  check->add_option("SUBMISSION", folder, "folder holding the shader files the task names");
  check->add_option("--vert", vertex, "the vertex shader file");
  check->add_option("--frag", fragment, "the fragment shader file");
  check->add_option("--json", json_path, "write the JSON report here ('-': standard output)");
  check->add_option("--out", out_dir, "write the report and the renders into this folder");
  check->add_option("--backend", backend, "egl (default), egl-device or osmesa");
  check->add_option("--resolution", resolution, "render size in pixels (default: the task's)")
      ->check(CLI::Range(16, 2048));
  check->add_flag("--quiet", quiet, "print nothing; the exit code says it all");

  std::vector<std::string> verify_tasks;
  std::string samples_root = grader::runner::default_samples_root();
  CLI::App* verify = app.add_subcommand(
      "verify", "CI for the tasks: the reference passes, and every sample submission gets its labelled verdict.");
  verify->add_option("TASK", verify_tasks, "tasks to verify (default: all)");
  verify->add_option("--samples", samples_root, "folder of sample submissions, one sub-folder per task");
  verify->add_option("--backend", backend, "egl (default), egl-device or osmesa");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kGraderError;
  }
  if (check->parsed())
    return run_check(task, folder, vertex, fragment, json_path, out_dir, backend, resolution, quiet);
  if (verify->parsed()) return run_verify(verify_tasks, samples_root, backend, isatty(STDOUT_FILENO) != 0);
  if (verify->parsed()) return run_verify(verify_tasks, samples_root, backend, isatty(STDOUT_FILENO) != 0);
  return kGraderError;
}
