// The worker pool by itself, with trivial jobs (no GL): every job's outcome comes back once,
// and a job that hangs, crashes or takes all memory costs only itself.
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "classroom/worker_pool.h"
#include "support/temp_folder.h"

namespace grader::runner {
namespace {

using Kind = WorkerPool::Outcome::Kind;

IsolationLimits limits(double seconds, std::size_t memory_bytes = 0) {
  IsolationLimits l;
  l.seconds = seconds;
  l.memory_bytes = memory_bytes;
  return l;
}

// A worker body with nothing to open, whose job is `job`.
WorkerPool::Open body(WorkerPool::Job job) {
  return [job]() -> Result<WorkerPool::Job> { return job; };
}

std::vector<std::size_t> jobs(std::size_t count) {
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < count; ++i) all.push_back(i);
  return all;
}

// Runs `pool` over `jobs` and collects the outcomes, by job.
struct Collected {
  WorkerPool::End end;
  std::map<std::size_t, std::vector<WorkerPool::Outcome>> outcomes;
};

Collected run(const WorkerPool& pool, const std::vector<std::size_t>& jobs,
              const volatile int* stop_requested = nullptr) {
  Collected c;
  WorkerPool::Listener listener;
  listener.outcome = [&](const WorkerPool::Outcome& o) { c.outcomes[o.job].push_back(o); };
  c.end = pool.run(jobs, stop_requested, listener);
  return c;
}

TEST(WorkerPool, EveryJobsOutcomeComesBackOnceUnderItsOwnNumber) {
  const std::vector<std::size_t> numbers = {3, 7, 0, 11, 42, 5, 8, 1, 19, 2};
  const WorkerPool pool(3, limits(10), body([](std::size_t) { return Result<void>(); }));
  const Collected c = run(pool, numbers);
  EXPECT_EQ(c.end.error, "");
  EXPECT_FALSE(c.end.stopped_now);
  EXPECT_EQ(c.end.given_out, numbers.size());
  ASSERT_EQ(c.outcomes.size(), numbers.size());
  for (std::size_t n : numbers) {
    ASSERT_EQ(c.outcomes.at(n).size(), 1u) << n;
    EXPECT_EQ(c.outcomes.at(n)[0].kind, Kind::done) << n;
  }
}

TEST(WorkerPool, AResultThatCouldNotBeWrittenComesBackWithWhyOnOneLine) {
  const WorkerPool pool(2, limits(10), body([](std::size_t index) {
                          if (index == 2) return Result<void>(fail("disk\nfull"));
                          return Result<void>();
                        }));
  const Collected c = run(pool, jobs(4));
  ASSERT_EQ(c.outcomes.size(), 4u);
  EXPECT_EQ(c.outcomes.at(2)[0].kind, Kind::not_written);
  EXPECT_EQ(c.outcomes.at(2)[0].why, "disk full");
  EXPECT_EQ(c.outcomes.at(3)[0].kind, Kind::done);
}

TEST(WorkerPool, AJobPastTheLimitTimesOutAndAFreshWorkerDoesTheRest) {
  // One worker: the jobs after the one that hangs can only be done by its successor.
  const WorkerPool pool(1, limits(0.3), body([](std::size_t index) {
                          if (index == 1) std::this_thread::sleep_for(std::chrono::seconds(30));
                          return Result<void>();
                        }));
  const auto start = std::chrono::steady_clock::now();
  const Collected c = run(pool, jobs(4));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_EQ(c.end.error, "");
  ASSERT_EQ(c.outcomes.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) ASSERT_EQ(c.outcomes.at(i).size(), 1u) << i;
  EXPECT_EQ(c.outcomes.at(1)[0].kind, Kind::timed_out);
  EXPECT_NE(c.outcomes.at(1)[0].why.find("signal 9"), std::string::npos) << c.outcomes.at(1)[0].why;
  for (std::size_t i : {0u, 2u, 3u}) EXPECT_EQ(c.outcomes.at(i)[0].kind, Kind::done) << i;
}

TEST(WorkerPool, ASegfaultIsACrashAndLaterJobsStillComplete) {
  const WorkerPool pool(1, limits(10), body([](std::size_t index) {
                          if (index == 2) std::raise(SIGSEGV);
                          return Result<void>();
                        }));
  const Collected c = run(pool, jobs(5));
  EXPECT_EQ(c.end.error, "");
  ASSERT_EQ(c.outcomes.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) ASSERT_EQ(c.outcomes.at(i).size(), 1u) << i;
  EXPECT_EQ(c.outcomes.at(2)[0].kind, Kind::crashed);
  EXPECT_NE(c.outcomes.at(2)[0].why.find("signal 11"), std::string::npos) << c.outcomes.at(2)[0].why;
  for (std::size_t i : {0u, 1u, 3u, 4u}) EXPECT_EQ(c.outcomes.at(i)[0].kind, Kind::done) << i;
}

TEST(WorkerPool, AJobPastTheMemoryLimitIsOutOfMemory) {
  const WorkerPool pool(1, limits(20, kDefaultMemoryBytes), body([](std::size_t index) {
                          if (index == 0) {
                            char* volatile block = new char[std::size_t{64} << 30];  // past 4 GiB
                            block[0] = 1;
                          }
                          return Result<void>();
                        }));
  const Collected c = run(pool, jobs(2));
  ASSERT_EQ(c.outcomes.size(), 2u);
  EXPECT_EQ(c.outcomes.at(0)[0].kind, Kind::out_of_memory);
  EXPECT_NE(c.outcomes.at(0)[0].why.find("memory limit of 4096 MB"), std::string::npos);
  EXPECT_EQ(c.outcomes.at(1)[0].kind, Kind::done);
}

// A slow start (a GL context, the reference) is not the job's time.
TEST(WorkerPool, TheTimeLimitCountsFromWhenTheWorkerIsReady) {
  const WorkerPool pool(2, limits(0.3), []() -> Result<WorkerPool::Job> {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    return [](std::size_t) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      return Result<void>();
    };
  });
  const Collected c = run(pool, jobs(4));
  EXPECT_EQ(c.end.error, "");
  ASSERT_EQ(c.outcomes.size(), 4u);
  for (const auto& [job, outcomes] : c.outcomes) EXPECT_EQ(outcomes[0].kind, Kind::done) << job;
}

TEST(WorkerPool, AWorkerThatCannotOpenItsSessionEndsTheRunWithItsMessage) {
  const WorkerPool pool(2, limits(10),
                        []() -> Result<WorkerPool::Job> { return fail("the reference does not compile"); });
  const Collected c = run(pool, jobs(3));
  EXPECT_EQ(c.end.error, "the reference does not compile");
  EXPECT_TRUE(c.outcomes.empty());
}

TEST(WorkerPool, NoJobsStartNoWorker) {
  // A worker would leave this file behind when it opens.
  const grader::support::ScopedTestFolder folder;
  const std::filesystem::path mark = folder.path() / "opened";
  const WorkerPool pool(2, limits(10), [mark]() -> Result<WorkerPool::Job> {
    std::ofstream(mark) << "opened";
    return [](std::size_t) { return Result<void>(); };
  });
  const Collected c = run(pool, {});
  EXPECT_EQ(c.end.error, "");
  EXPECT_EQ(c.end.given_out, 0u);
  EXPECT_TRUE(c.outcomes.empty());
  EXPECT_FALSE(std::filesystem::exists(mark));
}

TEST(WorkerPool, GiveOutFalseHoldsTheRestBackAndTheJobsInFlightFinish) {
  const WorkerPool pool(1, limits(10), body([](std::size_t) { return Result<void>(); }));
  std::vector<std::size_t> seen;
  WorkerPool::Listener listener;
  listener.outcome = [&](const WorkerPool::Outcome& o) { seen.push_back(o.job); };
  listener.give_out = [&] { return seen.empty(); };
  const WorkerPool::End end = pool.run(jobs(5), nullptr, listener);
  EXPECT_EQ(end.error, "");
  EXPECT_EQ(end.given_out, 1u);
  EXPECT_EQ(seen, std::vector<std::size_t>{0});
}

TEST(WorkerPool, AFirstStopRequestStartsNothingMoreAndIsToldOnce) {
  const WorkerPool pool(2, limits(10), body([](std::size_t) { return Result<void>(); }));
  volatile int stop = 1;
  int told = 0;
  std::size_t in_flight = 99;
  WorkerPool::Listener listener;
  listener.outcome = [](const WorkerPool::Outcome&) { ADD_FAILURE() << "no job may start"; };
  listener.stopping = [&](std::size_t n) {
    ++told;
    in_flight = n;
  };
  const WorkerPool::End end = pool.run(jobs(4), &stop, listener);
  EXPECT_EQ(end.error, "");
  EXPECT_FALSE(end.stopped_now);
  EXPECT_EQ(end.given_out, 0u);
  EXPECT_EQ(told, 1);
  EXPECT_EQ(in_flight, 0u);
}

TEST(WorkerPool, ASecondStopRequestKillsTheWorkersAndNamesTheJobsTheyHeld) {
  // Two workers: job 1 hangs; when job 0 is done the stop count reaches 2.
  const WorkerPool pool(2, limits(30), body([](std::size_t index) {
                          if (index == 1) std::this_thread::sleep_for(std::chrono::seconds(30));
                          return Result<void>();
                        }));
  volatile int stop = 0;
  std::vector<std::size_t> seen;
  WorkerPool::Listener listener;
  listener.outcome = [&](const WorkerPool::Outcome& o) {
    seen.push_back(o.job);
    stop = 2;
  };
  const auto start = std::chrono::steady_clock::now();
  const WorkerPool::End end = pool.run(jobs(4), &stop, listener);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  EXPECT_TRUE(end.stopped_now);
  EXPECT_EQ(seen, std::vector<std::size_t>{0});
  EXPECT_EQ(end.held, std::vector<std::size_t>{1});
  EXPECT_EQ(end.given_out, 2u);
}

}  // namespace
}  // namespace grader::runner
