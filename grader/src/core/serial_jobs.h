// Jobs run one after the other on a thread of their own, in the order they were added, while the
// caller goes on: the session judges a setup's renders while the GL thread draws the next
// setup's (session/session.cpp). Each job's result (or exception) comes back through its future.
// The thread lives as long as the object: made per use, it never outlives a fork.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <utility>

namespace grader {

class SerialJobs {
 public:
  SerialJobs() : thread_([this] { run(); }) {}
  // Runs what is still queued, then ends the thread.
  ~SerialJobs() {
    {
      const std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_one();
    thread_.join();
  }
  SerialJobs(const SerialJobs&) = delete;
  SerialJobs& operator=(const SerialJobs&) = delete;

  template <class F>
  auto add(F job) -> std::future<decltype(job())> {
    std::packaged_task<decltype(job())()> task(std::move(job));
    auto result = task.get_future();
    {
      const std::lock_guard lock(mutex_);
      jobs_.emplace_back([task = std::move(task)]() mutable { task(); });
    }
    ready_.notify_one();
    return result;
  }

 private:
  void run() {
    for (;;) {
      std::move_only_function<void()> job;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return closed_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      job();  // a packaged_task: what it throws goes to its future
    }
  }

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::move_only_function<void()>> jobs_;
  bool closed_ = false;
  std::thread thread_;  // last: started once the rest is made
};

}  // namespace grader
