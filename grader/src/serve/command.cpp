#include "serve/command.h"


#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "classroom/image_writer.h"
#include "classroom/worker_pool.h"
#include "core/install_paths.h"
#include "grader/task.h"
#include "report/markup.h"
#include "session/isolate.h"
#include "spec/task.h"

namespace grader::serve {
namespace {

namespace fs = std::filesystem;

int refuse(const std::string& why) {
  std::cerr << "grader: error: " << report::terminal_text(why) << "\n";
  return 2;
}

// The course password: the file's first line, without the spaces around it.
Result<std::string> read_token(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail("cannot read the token file '" + path + "'");
  std::string line;
  std::getline(in, line);
  const auto first = line.find_first_not_of(" \t\r\n"), last = line.find_last_not_of(" \t\r\n");
  if (first == std::string::npos) return fail("the token file '" + path + "' is empty: put the course password on its first line");
  return line.substr(first, last - first + 1);
}

}  // namespace

int run_serve(const ServeCommand& command, const volatile int* stop) {
  std::vector<std::string> names = command.tasks;
  if (names.empty()) names = list_tasks();
  if (names.empty()) return refuse("no tasks to serve: name a task folder (grader serve TASK...)");
  std::vector<spec::Task> tasks;
  PoolOptions pool;
  for (const std::string& name : names) {
    auto task = load_task(name);
    if (!task) return refuse(format_problem(task.error()));
    bool twice = false;
    for (const spec::Task& t : tasks)
      if (t.name == task->name) {
        if (fs::weakly_canonical(t.spec_path) != fs::weakly_canonical(task->spec_path))
          return refuse("two tasks are called '" + t.name + "' (" + t.spec_path + " and " + task->spec_path +
                        "): a page is found by its task's name, so serve one of them");
        twice = true;
      }
    if (twice) continue;
    if (Result<void> fits = spec::check_memory(*task, task->resolution, command.memory_bytes); !fits)
      return refuse(fits.error().message + " (raise --memory-mb, or give 0 for no limit)");
    pool.worker.tasks.push_back(fs::absolute(task->spec_path).string());
    tasks.push_back(std::move(*task));
  }
  ServeOptions server = command.server;
  if (!command.token_file.empty()) {
    auto token = read_token(command.token_file);
    if (!token) return refuse(format_problem(token.error()));
    server.token = *token;
  }
  auto backend = engine::parse_backend(command.backend);
  if (!backend) return refuse(format_problem(backend.error()));
  pool.workers = command.workers > 0 ? command.workers : runner::WorkerPool::cores();
  pool.seconds = command.timeout;
  pool.queue = command.queue;
  pool.worker.check.backend = *backend;
  pool.worker.check.cache_dir = command.cache_dir;
  // A judging thread per worker only where the workers leave a core free (as `grade` does).
  pool.worker.check.parallel_judging = pool.workers < runner::WorkerPool::cores();
  pool.worker.memory_bytes = command.memory_bytes;
  pool.worker.open_at_start = std::min<std::size_t>(tasks.size(), kSessionsPerWorker);
  pool.worker.sandbox = command.sandbox;
  pool.command = {executable_path().string(), "serve-worker"};
  // One process encodes every worker's pictures (started while this process has one thread).
  auto writer = runner::ImageWriter::start();
  if (writer) pool.worker.image_writer = (*writer)->name();
  auto started_pool = CheckPool::start(pool);
  if (!started_pool) return refuse(format_problem(started_pool.error()));
  auto started = Server::start(tasks, server, std::move(*started_pool));
  if (!started) return refuse(format_problem(started.error()));
  const std::unique_ptr<Server>& s = *started;
  const bool six = server.host.find(':') != std::string::npos;
  std::cout << "grader serve: http://" << (six ? "[" + server.host + "]" : server.host) << ":" << s->port()
            << "/ (" << tasks.size() << " task" << (tasks.size() == 1 ? "" : "s") << ", " << pool.workers
            << " worker" << (pool.workers == 1 ? "" : "s") << "); Ctrl-C stops it" << std::endl;
  // Until the workers are ready, and then until told to stop.
  bool said_ready = false;
  while (*stop == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const PoolStatus status = s->pool().status();
    if (!said_ready && status.ready > 0) {
      std::cout << "grader serve: ready" << std::endl;
      said_ready = true;
    }
  }
  std::cout << "grader serve: stopping" << std::endl;
  return 0;
}

}  // namespace grader::serve
