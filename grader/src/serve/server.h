// `grader serve`: the HTTP side (libmicrohttpd, docs/platform.md says why that library). It
// answers
//   GET  /                       the tasks offered (serve/pages.h)
//   GET  /tasks/<name>           a task's page
//   GET  /api/tasks              the tasks as JSON
//   POST /api/check/<name>       multipart/form-data, the fields `vertex` and `fragment`: the
//                                JSON report; with ?with=html, {"report": ..., "html": ...}
//   GET  /healthz                200 {"ready": true, ...} once a worker is ready, else 503
// and nothing else (404). A request it cannot take gets {"error": "..."} and its status: 400,
// 401, 404, 405, 408, 413, 415, 429 (Retry-After), 500, 503 (Retry-After). The server keeps no
// state between requests; the untrusted code runs only in the workers (serve/pool.h).
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "grader/problem.h"
#include "serve/pages.h"
#include "serve/pool.h"

namespace grader::spec {
struct Task;
}

namespace grader::serve {

struct ServeOptions {
  std::string host = "127.0.0.1";  // loopback unless told otherwise
  int port = 8080;                 // 0: any free port (port() says which)
  std::size_t max_request_bytes = std::size_t{640} << 10;  // a check's whole body
  double rate_per_minute = 30;  // checks per client address; <= 0 no limit
  double burst = 10;            // checks a client may make at once before its rate applies
  double request_seconds = 30;  // a request's whole upload, from its first byte
  double idle_seconds = 15;     // a connection with nothing sent or received
  unsigned connections = 256;   // open at once, at most
  unsigned connections_per_client = 16;
  std::string token;            // the course password, "" none (--token-file)
  std::string keep_dir;         // where each check's files and report are kept, "" nowhere
  bool forwarded = false;       // the client is the last address of X-Forwarded-For (a proxy's)
};

class Server {
 public:
  // Listens and serves until destroyed. `tasks`: in the order of PoolOptions::worker.tasks.
  static Result<std::unique_ptr<Server>> start(std::vector<spec::Task> tasks, const ServeOptions& options,
                                               std::unique_ptr<CheckPool> pool);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  int port() const;
  const CheckPool& pool() const;
  struct State;

 private:
  explicit Server(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace grader::serve
