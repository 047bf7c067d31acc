// `grader serve` as a test starts it: the grader binary, a port of its own, its output in a log
// file, stopped (SIGTERM, then SIGKILL) when the test is done with it. No HTTP here
// (serve_client.h sends the requests), so the browser tests use it too.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace grader::support {

// The server, started with `arguments` after "serve" and stopped (SIGTERM, then SIGKILL) when
// this goes. Its standard output and error go to `log`; port() is read from its first line.
class ServeProcess {
 public:
  ServeProcess(const std::vector<std::string>& arguments, const std::string& log,
               const std::vector<std::string>& environment = {}) : log_(log) {
    std::vector<std::string> argv{GRADER_BINARY, "serve", "--port", "0"};
    argv.insert(argv.end(), arguments.begin(), arguments.end());
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    std::vector<std::string> env_strings;
    for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
    env_strings.insert(env_strings.end(), environment.begin(), environment.end());
    std::vector<char*> env;
    for (std::string& e : env_strings) env.push_back(e.data());
    env.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
  }
  ~ServeProcess() { stop(); }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  // Waits (at most `seconds`) until the server says it is ready; false if it never does.
  bool wait_ready(double seconds = 120) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      const std::string text = log();
      std::smatch m;
      if (port_ == 0 && std::regex_search(text, m, std::regex(R"(http://[^ ]*:([0-9]+)/)"))) port_ = std::stoi(m[1]);
      if (port_ != 0 && text.find("grader serve: ready") != std::string::npos) return true;
      if (exited()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
  }
  int port() const { return port_; }
  pid_t pid() const { return pid_; }
  std::string url(const std::string& path) const { return "http://127.0.0.1:" + std::to_string(port_) + path; }
  std::string log() const {
    std::ifstream in(log_);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  bool exited() {
    if (pid_ <= 0) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      exit_status_ = status;
      pid_ = -1;
      return true;
    }
    return false;
  }
  // Its worker processes.
  std::vector<pid_t> workers() const {
    // Each thread's children: the workers are started by the pool's thread, not the main one.
    std::vector<pid_t> found;
    std::error_code ec;
    for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid_) + "/task", ec)) {
      std::ifstream children(task.path() / "children");
      for (pid_t p; children >> p;) {
        // Not the image writer, a fork of the server: the workers run `grader serve-worker`.
        std::ifstream in("/proc/" + std::to_string(p) + "/cmdline");
        const std::string command(std::istreambuf_iterator<char>(in), {});
        if (command.find("serve-worker") != std::string::npos) found.push_back(p);
      }
    }
    return found;
  }
  // Resident memory of the server process alone, KiB.
  long rss_kib() const { return status_field(pid_, "VmRSS:"); }
  static long status_field(pid_t pid, const std::string& field) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(in, line);)
      if (line.starts_with(field)) return std::stol(line.substr(field.size()));
    return -1;
  }
  // Stops it as Ctrl-C would; returns its exit status as waitpid gives it.
  int stop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      for (int i = 0; i < 200 && !exited(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (pid_ > 0) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &exit_status_, 0);
        pid_ = -1;
      }
    }
    return exit_status_;
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
  int port_ = 0;
  int exit_status_ = -1;
};

}  // namespace grader::support
