// core/serial_jobs.h: jobs run one after the other on one thread other than the caller's, in the
// order added; each result, or what the job threw, comes back through its future; what is still
// queued when the object goes runs before its destructor returns.
#include "core/serial_jobs.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace grader {
namespace {

TEST(SerialJobs, RunsTheJobsInOrderOnOneOtherThreadAndReturnsEachResult) {
  std::vector<int> order;  // touched by the jobs' thread alone until the futures are read
  std::vector<std::thread::id> threads;
  std::vector<std::future<int>> results;
  {
    SerialJobs jobs;
    for (int i = 0; i < 50; ++i)
      results.push_back(jobs.add([i, &order, &threads] {
        // The early jobs take longer: a second thread running them would let later ones pass.
        if (i < 3) std::this_thread::sleep_for(std::chrono::milliseconds(5));
        order.push_back(i);
        threads.push_back(std::this_thread::get_id());
        return i * i;
      }));
    for (int i = 0; i < 50; ++i) EXPECT_EQ(results[static_cast<std::size_t>(i)].get(), i * i);
  }
  ASSERT_EQ(order.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(order[static_cast<std::size_t>(i)], i);
  for (const std::thread::id& id : threads) {
    EXPECT_EQ(id, threads.front());
    EXPECT_NE(id, std::this_thread::get_id());
  }
}

TEST(SerialJobs, WhatAJobThrowsComesBackThroughItsFutureAndTheNextJobsStillRun) {
  SerialJobs jobs;
  auto failing = jobs.add([]() -> int { throw std::runtime_error("the job's own words"); });
  auto next = jobs.add([] { return std::string("still run"); });
  try {
    failing.get();
    ADD_FAILURE() << "the exception did not come back";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "the job's own words");
  }
  EXPECT_EQ(next.get(), "still run");
}

TEST(SerialJobs, TheDestructorRunsWhatIsStillQueued) {
  std::atomic<int> ran{0};
  {
    SerialJobs jobs;
    for (int i = 0; i < 20; ++i)
      jobs.add([&ran] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        ++ran;
      });
  }  // no future read: the jobs must all have run all the same
  EXPECT_EQ(ran.load(), 20);
}

}  // namespace
}  // namespace grader
