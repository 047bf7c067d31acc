// The parts of `grader serve` that need no server: the frames the workers speak, the rate of a
// client, the sandbox a worker enters, and the pages.
#ifdef GRADER_HAVE_SERVE
#include <errno.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "serve/pages.h"
#include "serve/protocol.h"
#include "serve/rate.h"
#include "serve/sandbox.h"

namespace grader::serve {
namespace {

TEST(Frames, ComeBackWholeHoweverTheBytesArrive) {
  const Frame sent{'C', {"3", "phong_vert.glsl", std::string("void main() {}\0\xff", 17), "", "x"}};
  const std::string bytes = encode_frame(sent) + encode_frame(Frame{'R', {}});
  for (std::size_t step : {std::size_t{1}, std::size_t{7}, bytes.size()}) {
    FrameReader reader;
    std::vector<Frame> got;
    for (std::size_t at = 0; at < bytes.size(); at += step) {
      reader.add(std::string_view(bytes).substr(at, step));
      bool broken = false;
      while (auto frame = reader.next(broken)) got.push_back(*frame);
      ASSERT_FALSE(broken);
    }
    ASSERT_EQ(got.size(), 2u) << "step " << step;
    EXPECT_EQ(got[0].type, 'C');
    EXPECT_EQ(got[0].fields, sent.fields);
    EXPECT_EQ(got[1].type, 'R');
    EXPECT_TRUE(got[1].fields.empty());
    EXPECT_EQ(reader.pending(), 0u);
  }
}

TEST(Frames, BytesThatCannotBeAFrameAreSaidToBeBroken) {
  // A field that runs past its frame.
  std::string bytes = encode_frame(Frame{'A', {"abc"}});
  bytes[5] = 100;  // the field's length, larger than the frame
  FrameReader reader;
  reader.add(bytes);
  bool broken = false;
  EXPECT_FALSE(reader.next(broken));
  EXPECT_TRUE(broken);
  // A frame longer than any either side sends.
  FrameReader huge;
  huge.add(std::string("A\xff\xff\xff\x7f", 5));
  EXPECT_FALSE(huge.next(broken));
  EXPECT_TRUE(broken);
}

TEST(Frames, ReadFromAPipeKeepsWhatComesAfterTheFirst) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ASSERT_TRUE(write_frame(fds[1], Frame{'O', {"{}"}}));
  ASSERT_TRUE(write_frame(fds[1], Frame{'C', {"0", "a", "b", "c", "d"}}));
  ::close(fds[1]);
  FrameReader reader;
  auto first = read_frame(fds[0], reader);
  auto second = read_frame(fds[0], reader);
  auto none = read_frame(fds[0], reader);
  ::close(fds[0]);
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->type, 'O');
  EXPECT_EQ(second->fields.size(), 5u);
  EXPECT_FALSE(none);
}

TEST(Rate, ABurstThenOnePerIntervalEachClientOnItsOwn) {
  using Clock = RateLimiter::Clock;
  RateLimiter limiter(6, 2);  // one check every 10 s, two at once
  const Clock::time_point t0 = Clock::now();
  EXPECT_FALSE(limiter.take("a", t0));
  EXPECT_FALSE(limiter.take("a", t0));
  const std::optional<int> wait = limiter.take("a", t0);
  ASSERT_TRUE(wait);
  EXPECT_EQ(*wait, 10);
  EXPECT_FALSE(limiter.take("b", t0)) << "another client has its own bucket";
  EXPECT_TRUE(limiter.take("a", t0 + std::chrono::seconds(5)));
  EXPECT_FALSE(limiter.take("a", t0 + std::chrono::seconds(11)));
  EXPECT_TRUE(limiter.take("a", t0 + std::chrono::seconds(12)));
  RateLimiter none(0, 1);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(none.take("a", t0));
}

TEST(Rate, AFloodOfAddressesIsForgottenOnceTheirBucketsAreFull) {
  using Clock = RateLimiter::Clock;
  RateLimiter limiter(60, 1);
  const Clock::time_point t0 = Clock::now();
  for (int i = 0; i < 10000; ++i) limiter.take("client-" + std::to_string(i), t0);
  // A minute later every bucket is full again: a new client still gets its check, and the old
  // ones are limited as before once they ask again.
  const auto later = t0 + std::chrono::seconds(61);
  EXPECT_FALSE(limiter.take("newcomer", later));
  EXPECT_FALSE(limiter.take("client-1", later));
  EXPECT_TRUE(limiter.take("client-1", later));
  // As new clients keep coming, the old ones' full buckets are forgotten.
  for (int i = 0; i < 10000; ++i) limiter.take("later-" + std::to_string(i), later);
  EXPECT_LT(limiter.clients(), 15000u) << "the full buckets were not forgotten";
  // A flood of new addresses at one moment (none of their buckets full): memory stays bounded.
  RateLimiter flooded(1, 1);
  for (int i = 0; i < 200000; ++i) flooded.take("flood-" + std::to_string(i), t0);
  EXPECT_LE(flooded.clients(), std::size_t{1} << 17);
}

// In a child (the filter is for good): what grading needs still works, on every thread, and
// what reaches outside is refused.
TEST(Sandbox, RefusesTheNetworkNewProgramsAndProcessesOnEveryThread) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // A thread made before the filter, as the driver's render threads are.
    int early_result = -1;
    std::atomic<bool> go{false};
    std::thread early([&] {
      while (!go) std::this_thread::yield();
      const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
      early_result = fd < 0 && errno == EPERM ? 0 : 1;
    });
    if (!enter_sandbox()) _exit(10);
    go = true;
    early.join();
    if (early_result != 0) _exit(11);
    if (::socket(AF_INET6, SOCK_DGRAM, 0) >= 0 || errno != EPERM) _exit(12);
    if (::socket(AF_UNIX, SOCK_STREAM, 0) >= 0) _exit(13);
    char* argv[] = {const_cast<char*>("/bin/true"), nullptr};
    ::execv("/bin/true", argv);
    if (errno != EPERM) _exit(14);
    if (::fork() >= 0 || errno != EPERM) _exit(15);
    // Still allowed: threads, memory, files.
    bool ran = false;
    std::thread later([&] { ran = true; });
    later.join();
    if (!ran) _exit(16);
    std::vector<char> memory(64 << 20, 1);
    std::ofstream("/dev/null") << memory[100];
    _exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died: signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "10: no filter, 11: a thread made before it is not filtered, 12: a network "
                                       "socket, 13: a local socket, 14: exec, 15: fork, 16: threads";
}

TEST(Pages, TheIndexListsEveryTaskByItsTitleEscaped) {
  const std::string page = index_page({{"phong", "Phong <lighting> & more", {"a.vert"}, {"a.frag"}},
                                       {"my task", "", {"v"}, {"f"}}});
  EXPECT_NE(page.find("<a href=\"tasks/phong\">Phong &lt;lighting&gt; &amp; more</a>"), std::string::npos) << page;
  EXPECT_NE(page.find("<a href=\"tasks/my%20task\">my task</a>"), std::string::npos) << page;
  EXPECT_NE(page.find("name=\"viewport\""), std::string::npos);
  EXPECT_NE(page.find("<html lang=\"en\">"), std::string::npos);
}

TEST(Pages, TheTaskPageHasLabelledInputsAndItsDataCannotCloseTheScript) {
  const TaskEntry task{"phong", "Phong", {"phong_vert.glsl", "default_vert.glsl"}, {"</script><b>.frag"}};
  const std::string page = task_page(task, false, 640 * 1024, 256 * 1024);
  EXPECT_NE(page.find("<label for=\"vertex\">"), std::string::npos);
  EXPECT_NE(page.find("id=\"vertex\" name=\"vertex\""), std::string::npos);
  EXPECT_NE(page.find("<label for=\"fragment\">"), std::string::npos);
  EXPECT_NE(page.find("phong_vert.glsl or default_vert.glsl"), std::string::npos);
  EXPECT_EQ(page.find("</script><b>"), std::string::npos) << "a file name closed the script element";
  EXPECT_NE(page.find("&lt;/script&gt;&lt;b&gt;.frag"), std::string::npos);
  EXPECT_NE(page.find("sandbox=\"allow-scripts\""), std::string::npos) << "the report runs in a sandboxed frame";
  EXPECT_EQ(page.find("type=\"password\""), std::string::npos);
  EXPECT_NE(task_page(task, true, 1024, 1024).find("type=\"password\""), std::string::npos);
}

}  // namespace
}  // namespace grader::serve
#endif
