#include "classroom/worker_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace grader::runner {
namespace {

using Clock = std::chrono::steady_clock;
using Outcome = WorkerPool::Outcome;

struct Worker {
  pid_t pid = -1;
  int to_worker = -1;    // the coordinator writes job numbers here
  int from_worker = -1;  // and reads them back when done
  long busy_with = -1;   // the job, or -1 when idle
  bool ready = false;    // its session is open: the clock of its job runs from then
  Clock::time_point spawned, started;
  std::string buffer;
};

// The worker: `open` once, then job after job until its pipe closes, talking the protocol of
// worker_pool.h. `in`, `out`: its ends of the two pipes. Never returns.
[[noreturn]] void worker_main(const WorkerPool::Open& open, std::size_t memory_bytes, int in, int out) {
  signal(SIGINT, SIG_IGN);  // the coordinator decides when to stop
  signal(SIGTERM, SIG_DFL);
  prctl(PR_SET_PDEATHSIG, SIGKILL);  // and a coordinator killed with -9 takes its workers along
  if (getppid() == 1) _exit(0);
  limit_memory(memory_bytes);
  auto job = open();
  auto say = [&](const std::string& message) {
    [[maybe_unused]] auto written = ::write(out, message.data(), message.size());
  };
  if (!job) {
    say("E" + format_problem(job.error()) + "\n");
    _exit(2);
  }
  say("R\n");
  std::string line;
  char c;
  while (::read(in, &c, 1) == 1) {
    if (c != '\n') {
      line += c;
      continue;
    }
    const std::size_t index = std::stoul(line);
    line.clear();
    // "W<index> <why>" when the result could not be written (no newline can be in `why`).
    const Result<void> done = (*job)(index);
    std::string error = done ? "" : format_problem(done.error());
    std::replace(error.begin(), error.end(), '\n', ' ');
    const std::string reply =
        (error.empty() ? "D" + std::to_string(index) : "W" + std::to_string(index) + " " + error) + "\n";
    if (::write(out, reply.data(), reply.size()) < 0) break;
  }
  _exit(0);
}

// Ends a worker: closing its pipe lets an idle one exit; `kill_it` ends a busy one at once.
// `status`: where waitpid's status goes (null: nowhere).
void stop_worker(Worker& w, bool kill_it, int* status = nullptr) {
  if (w.pid <= 0) return;
  close(w.to_worker);
  close(w.from_worker);
  if (kill_it) kill(w.pid, SIGKILL);
  waitpid(w.pid, status, 0);
  w = Worker{};
}

// One run of a pool, in the coordinator: its workers and how far through the jobs it is.
class Run {
 public:
  Run(int processes, const IsolationLimits& limits, const WorkerPool::Open& open,
      const std::vector<std::size_t>& jobs, const volatile int* stop_requested,
      const WorkerPool::Listener& listener)
      : processes_(processes),
        limits_(limits),
        open_(open),
        jobs_(jobs),
        stop_requested_(stop_requested),
        listener_(listener) {}

  WorkerPool::End go();

 private:
  int stop_level() const { return stop_requested_ ? *stop_requested_ : 0; }
  // Whether another job may be given out: there is one, no stop request, the listener agrees.
  bool may_give_out() const {
    return next_ < jobs_.size() && stop_level() == 0 && (!listener_.give_out || listener_.give_out());
  }
  Result<void> start_workers();
  Worker start_worker();
  void assign(Worker& w);
  WorkerPool::End stop_now();
  Result<void> tend(Worker& w, short revents);
  Result<bool> listen(Worker& w, short revents);
  Result<void> replace(Worker& w, bool late);
  void stop_all() {
    for (Worker& w : workers_) stop_worker(w, true);
  }

  const int processes_;
  const IsolationLimits limits_;
  const WorkerPool::Open& open_;
  const std::vector<std::size_t>& jobs_;
  const volatile int* const stop_requested_;
  const WorkerPool::Listener& listener_;
  std::vector<Worker> workers_;
  std::size_t next_ = 0;  // the first job not given out yet
};

// Forks a worker with its two pipes. Returns it, or a Worker with no pid when it could not be
// started (errno says why).
Worker Run::start_worker() {
  int down[2], up[2];
  Worker w;
  if (pipe(down) != 0) return w;
  if (pipe(up) != 0) {
    close(down[0]);
    close(down[1]);
    return w;
  }
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    close(down[1]);
    close(up[0]);
    for (const Worker& other : workers_) {
      if (other.pid <= 0) continue;
      close(other.to_worker);
      close(other.from_worker);
    }
    worker_main(open_, limits_.memory_bytes, down[0], up[1]);
  }
  close(down[0]);
  close(up[1]);
  if (pid < 0) {
    close(down[1]);
    close(up[0]);
    return w;
  }
  w.pid = pid;
  w.to_worker = down[1];
  w.from_worker = up[0];
  w.spawned = Clock::now();
  return w;
}

// Starts the workers: `processes_` (0: one per core), no more than there are jobs, none for no
// jobs. Returns why none could be started, if none could.
Result<void> Run::start_workers() {
  const int pool = WorkerPool::pool_size(processes_, jobs_.size());
  for (int i = 0; i < pool && !jobs_.empty(); ++i) workers_.push_back(start_worker());
  if (!jobs_.empty() &&
      std::none_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.pid > 0; }))
    return fail(std::string("cannot start a worker process: ") + std::strerror(errno));
  return {};
}

// Gives worker `w` the next job, when it is running and one may be given out.
void Run::assign(Worker& w) {
  if (w.pid <= 0 || !may_give_out()) return;
  const std::string line = std::to_string(jobs_[next_]) + "\n";
  if (::write(w.to_worker, line.data(), line.size()) == static_cast<ssize_t>(line.size())) {
    w.busy_with = static_cast<long>(jobs_[next_]);
    w.started = Clock::now();
    ++next_;
  }
}

// The second stop request: every worker killed; the jobs they held get no outcome.
WorkerPool::End Run::stop_now() {
  WorkerPool::End end;
  end.stopped_now = true;
  end.given_out = next_;
  for (Worker& w : workers_) {
    if (w.busy_with >= 0) end.held.push_back(static_cast<std::size_t>(w.busy_with));
    stop_worker(w, true);
  }
  return end;
}

// Reads what worker `w` has said (`revents`: poll's answer for its pipe) and acts on each whole
// line: "R" starts its clock, "D"/"W" report its job and give it the next. Returns whether its
// pipe has closed, or the message of "E": it could not open its session.
Result<bool> Run::listen(Worker& w, short revents) {
  bool died = false;
  if (revents & (POLLIN | POLLHUP | POLLERR)) {
    char chunk[256];
    const ssize_t n = ::read(w.from_worker, chunk, sizeof chunk);
    if (n <= 0)
      died = true;
    else
      w.buffer.append(chunk, static_cast<std::size_t>(n));
  }
  for (std::size_t at; (at = w.buffer.find('\n')) != std::string::npos;) {
    const std::string message = w.buffer.substr(0, at);
    w.buffer.erase(0, at + 1);
    if (message.starts_with("E")) return fail(message.substr(1));
    if (message == "R") {  // its session is open: the clock starts now
      w.ready = true;
      w.started = Clock::now();
      continue;
    }
    if (w.busy_with >= 0) {
      Outcome outcome{Outcome::Kind::done, static_cast<std::size_t>(w.busy_with), ""};
      if (message.starts_with("W")) {
        outcome.kind = Outcome::Kind::not_written;
        outcome.why = message.find(' ') == std::string::npos ? std::string("unknown error")
                                                             : message.substr(message.find(' ') + 1);
      }
      listener_.outcome(outcome);
      w.busy_with = -1;
    }
    w.started = Clock::now();
    assign(w);
  }
  return died;
}

// Ends worker `w`, which has died or run past the time limit (`late`: kill it), reports the
// job it held and starts a fresh worker in its place when jobs are left to give out. Returns
// the error that ends the run when it was not ready yet (not its job's doing).
Result<void> Run::replace(Worker& w, bool late) {
  const long index = w.busy_with;
  const bool was_ready = w.ready;
  int status = 0;
  stop_worker(w, late, &status);
  if (!was_ready) {  // not the job's doing: it never got to it
    stop_all();
    return fail("a worker ended while opening its grading session (" +
                describe_ending(status, limits_.memory_bytes) + ")" + memory_limit_hint(limits_.memory_bytes));
  }
  // This job ends here; a fresh worker takes its place.
  if (index >= 0) {
    const Outcome::Kind kind = late                        ? Outcome::Kind::timed_out
                               : ran_out_of_memory(status) ? Outcome::Kind::out_of_memory
                                                           : Outcome::Kind::crashed;
    listener_.outcome(
        Outcome{kind, static_cast<std::size_t>(index), describe_ending(status, limits_.memory_bytes)});
  }
  if (may_give_out()) {
    w = start_worker();
    assign(w);
  }
  return {};
}

// Looks after worker `w` once poll has answered (`revents`): its messages, its time limit, its
// start-up, its ending. Returns the error that ends the run, if any (every worker is killed).
Result<void> Run::tend(Worker& w, short revents) {
  const Result<bool> heard = listen(w, revents);
  if (!heard) {  // it could not open its session
    stop_all();
    return fail(with_memory_hint(heard.error().message, limits_.memory_bytes));
  }
  const bool died = *heard;
  const auto now = Clock::now();
  const bool late = w.busy_with >= 0 && w.ready && limits_.seconds > 0 &&
                    std::chrono::duration<double>(now - w.started).count() > limits_.seconds;
  const bool slow_start =
      !w.ready && std::chrono::duration<double>(now - w.spawned).count() > kStartupSeconds;
  if (slow_start) {
    stop_all();
    return fail("a worker did not open its grading session within " +
                std::to_string(static_cast<int>(kStartupSeconds)) + " s");
  }
  if (!died && !late) return {};
  return replace(w, late);
}

// The run: start the workers, give each a job, then poll them until no job is in flight.
WorkerPool::End Run::go() {
  signal(SIGPIPE, SIG_IGN);
  WorkerPool::End end;
  if (auto started = start_workers(); !started) {
    end.error = started.error().message;
    return end;
  }
  for (Worker& w : workers_) assign(w);
  bool announced = false;
  while (true) {
    const auto in_flight = static_cast<std::size_t>(
        std::count_if(workers_.begin(), workers_.end(), [](const Worker& w) { return w.busy_with >= 0; }));
    if (stop_level() >= 2) return stop_now();
    if (stop_level() == 1 && !announced) {
      announced = true;
      if (listener_.stopping) listener_.stopping(in_flight);
    }
    // Done when no job is in flight and none is left to give out, or no worker is left to take
    // one. A worker that has no job while jobs are left (its first job could not be written:
    // it ended before it read it, say on failing to open its session) is still listened to,
    // so that what it said, or how it ended, decides the run.
    const bool alive =
        std::any_of(workers_.begin(), workers_.end(), [](const Worker& w) { return w.pid > 0; });
    if (in_flight == 0 && (!may_give_out() || !alive)) break;
    std::vector<pollfd> fds;
    for (const Worker& w : workers_) fds.push_back({w.pid > 0 ? w.from_worker : -1, POLLIN, 0});
    poll(fds.data(), fds.size(), 50);
    for (std::size_t k = 0; k < workers_.size(); ++k) {
      if (workers_[k].pid <= 0) continue;
      if (auto tended = tend(workers_[k], fds[k].revents); !tended) {
        end.error = tended.error().message;
        end.given_out = next_;
        return end;
      }
      if (workers_[k].busy_with < 0) assign(workers_[k]);  // a job it could not be given before
    }
  }
  for (Worker& w : workers_) stop_worker(w, false);
  end.given_out = next_;
  return end;
}

}  // namespace

WorkerPool::End WorkerPool::run(const std::vector<std::size_t>& jobs, const volatile int* stop_requested,
                                const Listener& listener) const {
  return Run(workers_, limits_, open_, jobs, stop_requested, listener).go();
}

int WorkerPool::cores() { return static_cast<int>(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))); }

int WorkerPool::pool_size(int workers, std::size_t jobs) {
  const int wanted = workers > 0 ? workers : cores();
  return std::max(1, static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(wanted), jobs)));
}

}  // namespace grader::runner
