#include <sys/wait.h>

#include <csignal>
#include <cstdlib>
#include <functional>
#include <thread>

#include <gtest/gtest.h>

#include "session/isolate.h"

namespace grader::runner {
namespace {

TEST(Isolate, PassesTheExitCodeThrough) {
  const IsolationResult r = run_isolated([] { return 7; }, {10.0, 0});
  EXPECT_EQ(r.ending, IsolationResult::Ending::exited);
  EXPECT_EQ(r.exit_code, 7);
}

// `grader check` does not wait for its child to end once the report is out (the ending of a GL
// driver's threads and a large heap): the same answers, whatever the work did.
TEST(Isolate, NotWaitingForTheChildToEndGivesTheSameAnswers) {
  IsolationLimits early{10.0, 0};
  early.wait_for_exit = false;
  const IsolationResult done = run_isolated([] { return 7; }, early);
  EXPECT_EQ(done.ending, IsolationResult::Ending::exited);
  EXPECT_EQ(done.exit_code, 7);
  const IsolationResult crashed = run_isolated(
      [] {
        std::raise(SIGSEGV);
        return 0;
      },
      early);
  EXPECT_EQ(crashed.ending, IsolationResult::Ending::crashed);
  early.seconds = 0.3;
  const IsolationResult slow = run_isolated(
      [](const std::function<void()>& ready) {
        ready();
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return 0;
      },
      early);
  EXPECT_EQ(slow.ending, IsolationResult::Ending::timed_out);
}

TEST(Isolate, StopsWorkThatRunsTooLong) {
  const IsolationResult r = run_isolated(
      [] {
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return 0;
      },
      {0.3, 0});
  EXPECT_EQ(r.ending, IsolationResult::Ending::timed_out);
  EXPECT_NE(r.message.find("longer than"), std::string::npos);
}

// The time limit is the student's: it counts from when the work says it is ready (its grading
// session open), so a slow start-up of the grader is not a timeout of the submission.
TEST(Isolate, TheTimeLimitCountsFromWhenTheWorkIsReady) {
  const IsolationResult slow_start = run_isolated(
      [](const std::function<void()>& ready) {
        std::this_thread::sleep_for(std::chrono::milliseconds(800));
        ready();
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        return 3;
      },
      {0.4, 0});
  EXPECT_EQ(slow_start.ending, IsolationResult::Ending::exited) << slow_start.message;
  EXPECT_EQ(slow_start.exit_code, 3);
  const IsolationResult slow_work = run_isolated(
      [](const std::function<void()>& ready) {
        ready();
        std::this_thread::sleep_for(std::chrono::seconds(30));
        return 0;
      },
      {0.3, 0});
  EXPECT_EQ(slow_work.ending, IsolationResult::Ending::timed_out);
  EXPECT_NE(slow_work.message.find("longer than 0.3 s"), std::string::npos) << slow_work.message;
}

// Work that is done (its report delivered) when the limit strikes, while its process ends, is
// not a timeout: one check, one report (found by probing: a pass and then a timeout). The race
// itself cannot be staged reliably, so the decision taken at the limit is tested on each case.
TEST(Isolate, AtTheLimitWorkThatIsDoneIsNotATimeout) {
  const int killed = W_EXITCODE(0, SIGKILL);
  const IsolationResult said_done = ending_at_limit(killed, 5, true, 0.3);
  EXPECT_EQ(said_done.ending, IsolationResult::Ending::exited);
  EXPECT_EQ(said_done.exit_code, 5);
  const IsolationResult exited_first = ending_at_limit(W_EXITCODE(1, 0), -1, true, 0.3);
  EXPECT_EQ(exited_first.ending, IsolationResult::Ending::exited);
  EXPECT_EQ(exited_first.exit_code, 1);
  const IsolationResult running = ending_at_limit(killed, -1, true, 0.3);
  EXPECT_EQ(running.ending, IsolationResult::Ending::timed_out);
  EXPECT_EQ(running.message, "it ran longer than 0.3 s");
  const IsolationResult never_ready = ending_at_limit(killed, -1, false, 180);
  EXPECT_EQ(never_ready.ending, IsolationResult::Ending::slow_start);
  EXPECT_NE(never_ready.message.find("within 180 s"), std::string::npos) << never_ready.message;
}

TEST(Isolate, ASegfaultEndsOnlyTheChild) {
  const IsolationResult r = run_isolated(
      [] {
        std::raise(SIGSEGV);
        return 0;
      },
      {10.0, 0});
  EXPECT_EQ(r.ending, IsolationResult::Ending::crashed);
  EXPECT_EQ(r.signal, SIGSEGV);
  EXPECT_NE(r.message.find("signal"), std::string::npos);
}

TEST(Isolate, AnAbortEndsOnlyTheChild) {
  const IsolationResult r = run_isolated([]() -> int { std::abort(); }, {10.0, 0});
  EXPECT_EQ(r.ending, IsolationResult::Ending::crashed);
  EXPECT_EQ(r.signal, SIGABRT);
}

TEST(Isolate, AMemoryLimitStopsAnAllocationThatIsTooLarge) {
  const IsolationResult r = run_isolated(
      [] {
        void* p = std::malloc(std::size_t{2} << 30);  // 2 GiB against a 512 MiB limit
        return p == nullptr ? 3 : 0;
      },
      {10.0, std::size_t{512} << 20});
  EXPECT_EQ(r.ending, IsolationResult::Ending::exited);
  EXPECT_EQ(r.exit_code, 3);
}

TEST(Isolate, ByDefaultTheChildHasAMemoryLimitAndReachingItIsACrashThatSaysSo) {
  IsolationLimits limits;
  limits.seconds = 20;
  EXPECT_EQ(limits.memory_bytes, std::size_t{4096} << 20);
  const IsolationResult r = run_isolated(
      [] {
        char* volatile block = new char[std::size_t{8} << 30];  // 8 GiB, past the default 4 GiB
        block[0] = 1;
        return 0;
      },
      limits);
  EXPECT_EQ(r.ending, IsolationResult::Ending::crashed);
  EXPECT_NE(r.message.find("memory limit of 4096 MB"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace grader::runner
