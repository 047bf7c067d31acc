#include "bench/child.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>

extern char** environ;

namespace grader::bench {

namespace {

// What a child sends back for a problem: its words and its place, as in_child reads them.
std::string problem_message(const Problem& problem) {
  return nlohmann::json{{"error", problem.message},
                        {"file", problem.where.file},
                        {"line", problem.where.line},
                        {"column", problem.where.column}}
      .dump();
}

// The child's work, run: its result's text, or the problem's (status 3).
std::string run_work(const std::function<Result<nlohmann::json>()>& work, int& status) {
  // The work returns its problems; nothing of ours throws one. This catch is only the last guard
  // for an exception a library throws (nlohmann::json on a wrong type, std::bad_alloc,
  // std::filesystem), which comes back as a problem in no file.
  try {
    Result<nlohmann::json> result = work();
    if (result) return result->dump();
    status = 3;
    return problem_message(result.error());
  } catch (const std::exception& e) {
    status = 3;
    Problem problem;
    problem.message = e.what();
    return problem_message(problem);
  }
}

}  // namespace

Result<nlohmann::json> in_child(const std::function<Result<nlohmann::json>()>& work,
                                const Environment& environment) {
  int fds[2];
  if (pipe(fds) != 0) return fail(std::string("pipe: ") + std::strerror(errno));
  std::cout << std::flush;
  std::cerr << std::flush;
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return fail(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    close(fds[0]);
    for (const auto& [name, value] : environment) setenv(name.c_str(), value.c_str(), 1);
    int status = 0;
    const std::string text = run_work(work, status);
    for (std::size_t at = 0; at < text.size();) {
      const ssize_t n = ::write(fds[1], text.data() + at, text.size() - at);
      if (n <= 0) break;
      at += static_cast<std::size_t>(n);
    }
    close(fds[1]);
    std::fflush(nullptr);
    _exit(status);
  }
  close(fds[1]);
  std::string text;
  char buffer[65536];
  for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    return fail(std::string("a measurement process died of signal ") + std::to_string(WTERMSIG(status)) +
                " (" + strsignal(WTERMSIG(status)) + ")");
  nlohmann::json result = nlohmann::json::parse(text, nullptr, false);
  if (result.is_discarded()) return fail(std::string("a measurement process sent no result"));
  if (result.is_object() && result.contains("error"))
    return fail(
        SourceLoc{result.value("file", std::string()), result.value("line", 0), result.value("column", 0)},
        result["error"].get<std::string>());
  return result;
}

ProcessRun run_process(const std::vector<std::string>& argv, const Environment& environment) {
  std::vector<std::string> env_strings;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    const std::string name = entry.substr(0, entry.find('='));
    const bool replaced =
        std::any_of(environment.begin(), environment.end(), [&](const auto& kv) { return kv.first == name; });
    if (!replaced) env_strings.push_back(entry);
  }
  for (const auto& [name, value] : environment) env_strings.push_back(name + "=" + value);
  std::vector<char*> args, envp;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const std::string& e : env_strings) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  ProcessRun run;
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = -1;
  if (posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), envp.data()) == 0) {
    int status = 0;
    rusage usage{};
    while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
    }
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    run.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  }
  run.seconds = seconds_since(start);
  posix_spawn_file_actions_destroy(&actions);
  return run;
}

double peak_rss_mb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::atof(line.c_str() + 6) / 1024.0;
  return 0;
}

double seconds_since(const std::chrono::steady_clock::time_point& start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : (values[n / 2 - 1] + values[n / 2]) / 2;
}

}  // namespace grader::bench
