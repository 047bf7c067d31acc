#include "serve/pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/eventfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <deque>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "serve/protocol.h"
#include "session/isolate.h"

extern char** environ;

namespace grader::serve {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

struct Pending {
  CheckRequest request;
  CheckPool::Done done;
};

struct Worker {
  pid_t pid = -1;
  int to = -1, from = -1;  // its request pipe and its answer pipe (our ends)
  bool ready = false;
  std::optional<Pending> job;
  std::set<std::size_t> tasks;  // the tasks it has opened (as far as the server knows)
  Clock::time_point spawned, started;
  FrameReader reader;
  int failures = 0;                  // starts in a row that failed
  Clock::time_point restart_at{};    // when a slot whose worker failed to start tries again
};

// A pipe whose ends are not inherited by any program this process starts.
bool cloexec_pipe(int fds[2]) { return ::pipe2(fds, O_CLOEXEC) == 0; }

}  // namespace

struct CheckPool::State {
  PoolOptions options;
  mutable std::mutex mutex;  // guards everything below but `workers`, the thread's own
  std::deque<Pending> queue;
  bool stopping = false;
  PoolStatus status;
  std::vector<int> pids;
  int wake = -1;  // an eventfd: a check queued, or the pool stopping
  std::vector<Worker> workers;
  std::thread thread;

  void run();
  void spawn(Worker& w);
  void end(Worker& w, bool kill_it, int* ended = nullptr);
  void answer(Worker& w, CheckAnswer answer);
  void hear(Worker& w, std::vector<std::pair<CheckPool::Done, CheckAnswer>>& done);
  void failed_start(Worker& w, const std::string& why);
  bool give(Worker& w, Pending& job);
  void publish();
};

// Starts a worker in slot `w`: the grader as `serve-worker`, its pipes as descriptors 3 and 4,
// its standard output onto our standard error; then its options, as its first frame.
void CheckPool::State::spawn(Worker& w) {
  int down[2], up[2];
  if (!cloexec_pipe(down)) return failed_start(w, std::string("pipe: ") + std::strerror(errno));
  if (!cloexec_pipe(up)) {
    ::close(down[0]);
    ::close(down[1]);
    return failed_start(w, std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, down[0], kRequestFd);
  posix_spawn_file_actions_adddup2(&actions, up[1], kAnswerFd);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  std::vector<char*> argv;
  for (const std::string& a : options.command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  // Its environment, with Mesa's shader cache off: that cache would write what the driver
  // compiles of every student's shader to disk (~/.cache/mesa_shader_cache), and nothing a
  // student sends is written unless --keep asks.
  std::vector<std::string> environment;
  for (char** e = environ; *e != nullptr; ++e)
    if (!std::string_view(*e).starts_with("MESA_SHADER_CACHE_DISABLE=")) environment.emplace_back(*e);
  environment.emplace_back("MESA_SHADER_CACHE_DISABLE=true");
  std::vector<char*> envp;
  for (std::string& e : environment) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(down[0]);
  ::close(up[1]);
  if (rc != 0) {
    ::close(down[1]);
    ::close(up[0]);
    return failed_start(w, "cannot start " + options.command[0] + ": " + std::strerror(rc));
  }
  w.pid = pid;
  w.to = down[1];
  w.from = up[0];
  w.ready = false;
  w.tasks.clear();
  w.reader = FrameReader{};
  w.spawned = Clock::now();
  const std::string first = options_frame(options.worker);
  if (::write(w.to, first.data(), first.size()) != static_cast<ssize_t>(first.size())) {
    end(w, true);
    return failed_start(w, "cannot send a worker its options");
  }
  for (std::size_t t = 0; t < std::min(options.worker.open_at_start, options.worker.tasks.size()); ++t)
    w.tasks.insert(t);
}

void CheckPool::State::end(Worker& w, bool kill_it, int* ended) {
  if (w.pid <= 0) return;
  ::close(w.to);
  ::close(w.from);
  if (kill_it) ::kill(w.pid, SIGKILL);
  ::waitpid(w.pid, ended, 0);
  w.pid = -1;
  w.to = w.from = -1;
  w.ready = false;
}

// A worker that could not start: the slot tries again later, later each time (1, 2, 4 .. 30 s).
void CheckPool::State::failed_start(Worker& w, const std::string& why) {
  w.failures = std::min(w.failures + 1, 6);
  w.restart_at = Clock::now() + std::chrono::seconds(std::min(30, 1 << (w.failures - 1)));
  std::lock_guard lock(mutex);
  status.trouble = why;
}

// Sends `job` to idle worker `w`. False when the worker is gone (the job stays with the caller).
bool CheckPool::State::give(Worker& w, Pending& job) {
  const CheckRequest& r = job.request;
  const Frame frame{'C',
                    {std::to_string(r.task), r.files[0].name, r.files[0].text, r.files[1].name, r.files[1].text,
                     r.page ? "page" : ""}};
  if (!write_frame(w.to, frame)) return false;
  w.started = Clock::now();
  w.tasks.insert(r.task);
  w.job = std::move(job);
  return true;
}

// Reads what worker `w` has written and acts on each whole frame; answers go to `done`.
void CheckPool::State::hear(Worker& w, std::vector<std::pair<CheckPool::Done, CheckAnswer>>& done) {
  char chunk[65536];
  const ssize_t n = ::read(w.from, chunk, sizeof chunk);
  bool gone = n <= 0 && !(n < 0 && (errno == EINTR || errno == EAGAIN));
  if (n > 0) w.reader.add(std::string_view(chunk, static_cast<std::size_t>(n)));
  for (;;) {
    bool broken = false;
    std::optional<Frame> frame = w.reader.next(broken);
    if (broken) {
      gone = true;
      ::kill(w.pid, SIGKILL);
      break;
    }
    if (!frame) break;
    if (frame->type == 'R') {
      w.ready = true;
      w.failures = 0;
      std::lock_guard lock(mutex);
      status.trouble.clear();
    } else if (frame->type == 'F') {
      end(w, true);
      failed_start(w, frame->fields.empty() ? "a worker could not start" : frame->fields[0]);
      return;
    } else if ((frame->type == 'A' || frame->type == 'E') && w.job) {
      CheckAnswer a;
      a.seconds = seconds_between(w.started, Clock::now());
      if (frame->type == 'A' && frame->fields.size() == 2) {
        a.report_json = std::move(frame->fields[0]);
        a.html = std::move(frame->fields[1]);
      } else {
        a.kind = CheckAnswer::Kind::failed;
        a.why = frame->fields.empty() ? "the worker could not check the files" : frame->fields[0];
      }
      {
        std::lock_guard lock(mutex);
        status.mean_check_seconds = status.mean_check_seconds == 0
                                        ? a.seconds
                                        : 0.8 * status.mean_check_seconds + 0.2 * a.seconds;
      }
      done.emplace_back(std::move(w.job->done), std::move(a));
      w.job.reset();
    }
  }
  if (!gone) return;
  // It ended: its check, if it held one, ends with it; a worker that never got ready failed to
  // start, and its slot waits before the next try.
  int status_code = 0;
  const bool was_ready = w.ready;
  end(w, false, &status_code);
  if (w.job) {
    CheckAnswer a;
    a.seconds = seconds_between(w.started, Clock::now());
    a.kind = runner::ran_out_of_memory(status_code) ? CheckAnswer::Kind::out_of_memory : CheckAnswer::Kind::crashed;
    a.why = runner::describe_ending(status_code, options.worker.memory_bytes);
    done.emplace_back(std::move(w.job->done), std::move(a));
    w.job.reset();
  }
  if (!was_ready)
    failed_start(w, "a worker ended while opening its grading session (" +
                        runner::describe_ending(status_code, options.worker.memory_bytes) + ")" +
                        runner::memory_limit_hint(options.worker.memory_bytes));
}

void CheckPool::State::publish() {
  std::lock_guard lock(mutex);
  status.workers = static_cast<int>(workers.size());
  status.ready = status.busy = 0;
  pids.clear();
  for (const Worker& w : workers) {
    if (w.pid > 0) pids.push_back(w.pid);
    if (w.ready) ++status.ready;
    if (w.job) ++status.busy;
  }
  status.queued = queue.size();
}

void CheckPool::State::run() {
  workers.resize(static_cast<std::size_t>(std::max(1, options.workers)));
  for (Worker& w : workers) spawn(w);
  for (;;) {
    std::vector<std::pair<CheckPool::Done, CheckAnswer>> done;
    const auto now = Clock::now();
    bool stop = false;
    {
      std::lock_guard lock(mutex);
      stop = stopping;
    }
    if (stop) break;
    // Slots whose worker failed to start try again when their wait is over.
    for (Worker& w : workers)
      if (w.pid <= 0 && now >= w.restart_at) spawn(w);
    // Checks to ready workers: the first queued to one that has its task open if one is free.
    for (;;) {
      std::optional<Pending> job;
      Worker* to = nullptr;
      {
        std::lock_guard lock(mutex);
        if (queue.empty()) break;
        const std::size_t task = queue.front().request.task;
        for (Worker& w : workers)
          if (w.pid > 0 && w.ready && !w.job && (to == nullptr || w.tasks.contains(task))) to = &w;
        if (to == nullptr) break;
        job = std::move(queue.front());
        queue.pop_front();
      }
      if (!give(*to, *job)) {
        std::lock_guard lock(mutex);
        queue.push_front(std::move(*job));
        ::kill(to->pid, SIGKILL);  // heard as gone below
        break;
      }
    }
    // Without a worker that can start, the checks waiting are told why instead of waiting on.
    {
      std::lock_guard lock(mutex);
      const bool none = std::none_of(workers.begin(), workers.end(), [](const Worker& w) { return w.pid > 0; });
      if (none && !status.trouble.empty())
        while (!queue.empty()) {
          CheckAnswer a;
          a.kind = CheckAnswer::Kind::stopped;
          a.why = status.trouble;
          done.emplace_back(std::move(queue.front().done), std::move(a));
          queue.pop_front();
        }
    }
    publish();
    for (auto& [callback, a] : done) callback(std::move(a));
    done.clear();
    // Wait for a worker's words, a new check, or the nearest time limit.
    std::vector<pollfd> fds{{wake, POLLIN, 0}};
    double wait = 0.25;
    for (const Worker& w : workers) {
      fds.push_back({w.pid > 0 ? w.from : -1, POLLIN, 0});
      if (w.pid > 0 && w.job && options.seconds > 0)
        wait = std::min(wait, options.seconds - seconds_between(w.started, Clock::now()));
      if (w.pid > 0 && !w.ready)
        wait = std::min(wait, runner::kStartupSeconds - seconds_between(w.spawned, Clock::now()));
    }
    ::poll(fds.data(), fds.size(), std::max(0, static_cast<int>(wait * 1000) + 1));
    if (fds[0].revents & POLLIN) {
      std::uint64_t count;
      [[maybe_unused]] auto r = ::read(wake, &count, sizeof count);
    }
    for (std::size_t k = 0; k < workers.size(); ++k) {
      Worker& w = workers[k];
      if (w.pid <= 0) continue;
      if (fds[k + 1].revents & (POLLIN | POLLHUP | POLLERR)) hear(w, done);
      if (w.pid <= 0) continue;
      const auto t = Clock::now();
      if (w.job && options.seconds > 0 && seconds_between(w.started, t) > options.seconds) {
        CheckAnswer a;
        a.kind = CheckAnswer::Kind::timed_out;
        a.seconds = seconds_between(w.started, t);
        done.emplace_back(std::move(w.job->done), std::move(a));
        w.job.reset();
        end(w, true);
        spawn(w);
      } else if (!w.ready && seconds_between(w.spawned, t) > runner::kStartupSeconds) {
        end(w, true);
        failed_start(w, "a worker did not open its grading session within " +
                            std::to_string(static_cast<int>(runner::kStartupSeconds)) + " s");
      }
    }
    // A worker that died holding no check is replaced at once (one that failed to start, later).
    for (Worker& w : workers)
      if (w.pid <= 0 && w.failures == 0) spawn(w);
    publish();
    for (auto& [callback, a] : done) callback(std::move(a));
  }
  // Stopping: every worker ends; every check not answered is answered.
  std::vector<std::pair<CheckPool::Done, CheckAnswer>> done;
  CheckAnswer stopped;
  stopped.kind = CheckAnswer::Kind::stopped;
  stopped.why = "the server is stopping";
  for (Worker& w : workers) {
    if (w.job) done.emplace_back(std::move(w.job->done), stopped);
    w.job.reset();
    end(w, true);
  }
  {
    std::lock_guard lock(mutex);
    while (!queue.empty()) {
      done.emplace_back(std::move(queue.front().done), stopped);
      queue.pop_front();
    }
  }
  publish();
  for (auto& [callback, a] : done) callback(std::move(a));
}

CheckPool::CheckPool(std::unique_ptr<State> state) : state_(std::move(state)) {}

Result<std::unique_ptr<CheckPool>> CheckPool::start(const PoolOptions& options) {
  if (options.command.empty()) return fail(std::string("no command to start a worker with"));
  auto state = std::make_unique<State>();
  state->options = options;
  state->wake = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (state->wake < 0) return fail(std::string("eventfd: ") + std::strerror(errno));
  signal(SIGPIPE, SIG_IGN);  // a worker that dies while it is sent a check ends only that check
  State* s = state.get();
  state->thread = std::thread([s] { s->run(); });
  return std::unique_ptr<CheckPool>(new CheckPool(std::move(state)));
}

void CheckPool::stop() {
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] auto w = ::write(state_->wake, &one, sizeof one);
  if (state_->thread.joinable()) state_->thread.join();
}

CheckPool::~CheckPool() {
  stop();
  ::close(state_->wake);
}

bool CheckPool::submit(CheckRequest request, Done done) {
  {
    std::lock_guard lock(state_->mutex);
    if (state_->stopping || state_->queue.size() >= state_->options.queue) return false;
    state_->queue.push_back(Pending{std::move(request), std::move(done)});
    state_->status.queued = state_->queue.size();
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] auto w = ::write(state_->wake, &one, sizeof one);
  return true;
}

PoolStatus CheckPool::status() const {
  std::lock_guard lock(state_->mutex);
  return state_->status;
}

double CheckPool::time_limit() const { return state_->options.seconds; }

std::vector<int> CheckPool::worker_pids() const {
  std::lock_guard lock(state_->mutex);
  return state_->pids;
}

}  // namespace grader::serve
