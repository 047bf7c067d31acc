// `grader serve` as a test meets it: the server started as a person starts it (the grader
// binary, a port of its own), and real HTTP requests to it on loopback through libcurl.
#pragma once

#include <curl/curl.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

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

// One file of a multipart body: the field, the file's name and its bytes.
struct Part {
  std::string field, filename, bytes;
};

struct Answer {
  long status = 0;      // 0: no HTTP answer (the connection closed or failed)
  std::string body;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string error;    // libcurl's, when status is 0
  nlohmann::json json() const { return nlohmann::json::parse(body, nullptr, false); }
};

namespace detail {
inline size_t keep_body(char* data, size_t size, size_t count, void* out) {
  static_cast<std::string*>(out)->append(data, size * count);
  return size * count;
}
inline size_t keep_header(char* data, size_t size, size_t count, void* out) {
  std::string line(data, size * count);
  const auto colon = line.find(':');
  if (colon != std::string::npos) {
    std::string name = line.substr(0, colon);
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    while (!value.empty() && (value.back() == '\r' || value.back() == '\n')) value.pop_back();
    (*static_cast<std::map<std::string, std::string>*>(out))[name] = value;
  }
  return size * count;
}
}  // namespace detail

// A request being made: an easy handle with its body, its headers and where the answer goes.
class Request {
 public:
  Request(const std::string& url, const std::vector<Part>& parts = {},
          const std::vector<std::string>& headers = {}, double timeout_seconds = 60)
      : curl_(curl_easy_init()) {
    curl_easy_setopt(curl_, CURLOPT_URL, url.c_str());
    curl_easy_setopt(curl_, CURLOPT_WRITEFUNCTION, &detail::keep_body);
    curl_easy_setopt(curl_, CURLOPT_WRITEDATA, &answer_.body);
    curl_easy_setopt(curl_, CURLOPT_HEADERFUNCTION, &detail::keep_header);
    curl_easy_setopt(curl_, CURLOPT_HEADERDATA, &answer_.headers);
    curl_easy_setopt(curl_, CURLOPT_TIMEOUT_MS, static_cast<long>(timeout_seconds * 1000));
    curl_easy_setopt(curl_, CURLOPT_NOSIGNAL, 1L);
    curl_easy_setopt(curl_, CURLOPT_PROXY, "");
    if (!parts.empty()) {
      mime_ = curl_mime_init(curl_);
      for (const Part& p : parts) {
        curl_mimepart* part = curl_mime_addpart(mime_);
        curl_mime_name(part, p.field.c_str());
        curl_mime_data(part, p.bytes.data(), p.bytes.size());
        if (!p.filename.empty()) curl_mime_filename(part, p.filename.c_str());
      }
      curl_easy_setopt(curl_, CURLOPT_MIMEPOST, mime_);
    }
    for (const std::string& h : headers) list_ = curl_slist_append(list_, h.c_str());
    // No "Expect: 100-continue" wait: the body goes at once, as browsers send it.
    list_ = curl_slist_append(list_, "Expect:");
    curl_easy_setopt(curl_, CURLOPT_HTTPHEADER, list_);
  }
  ~Request() {
    curl_easy_cleanup(curl_);
    if (mime_) curl_mime_free(mime_);
    curl_slist_free_all(list_);
  }
  Request(const Request&) = delete;
  Request& operator=(const Request&) = delete;
  CURL* handle() { return curl_; }
  void method(const char* name) { curl_easy_setopt(curl_, CURLOPT_CUSTOMREQUEST, name); }
  void raw_body(const std::string& body) {
    body_ = body;
    curl_easy_setopt(curl_, CURLOPT_POSTFIELDS, body_.data());
    curl_easy_setopt(curl_, CURLOPT_POSTFIELDSIZE, static_cast<long>(body_.size()));
  }
  // The answer, once the transfer ended with `code`.
  Answer finish(CURLcode code) {
    if (code == CURLE_OK) {
      curl_easy_getinfo(curl_, CURLINFO_RESPONSE_CODE, &answer_.status);
    } else {
      answer_.status = 0;
      answer_.error = curl_easy_strerror(code);
    }
    return answer_;
  }
  Answer perform() { return finish(curl_easy_perform(curl_)); }

 private:
  CURL* curl_;
  curl_mime* mime_ = nullptr;
  curl_slist* list_ = nullptr;
  std::string body_;
  Answer answer_;
};

inline Answer get(const std::string& url) { return Request(url).perform(); }
inline Answer post(const std::string& url, const std::vector<Part>& parts,
                   const std::vector<std::string>& headers = {}) {
  return Request(url, parts, headers).perform();
}

inline std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The two parts of a check: a submission folder's files as `task`'s file names name them.
inline std::vector<Part> shader_parts(const std::string& folder, const std::string& vertex,
                                      const std::string& fragment) {
  return {{"vertex", vertex, file_text(folder + "/" + vertex)}, {"fragment", fragment, file_text(folder + "/" + fragment)}};
}

}  // namespace grader::support
