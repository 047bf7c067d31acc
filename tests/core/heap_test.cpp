// core/heap.h: the heap is tuned once per process, huge pages asked for on its reserved top
// unless GRADER_HUGE_PAGES=0. Each case runs in a child process of its own (the tuning is
// once per process and cannot be undone).
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <malloc.h>
#include <thread>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/heap.h"

namespace grader {
namespace {

// The bytes of this process's mappings whose VmFlags hold `hg` (madvise(MADV_HUGEPAGE)).
std::size_t bytes_advised_huge() {
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  std::size_t start = 0, end = 0, total = 0;
  while (std::getline(smaps, line)) {
    if (line.find("VmFlags:") == 0) {
      std::istringstream flags(line.substr(8));
      std::string flag;
      while (flags >> flag)
        if (flag == "hg") total += end - start;
      continue;
    }
    // A mapping's first line: "start-end perms ...", both in hex.
    const std::size_t dash = line.find('-');
    const std::size_t space = line.find(' ');
    if (dash != std::string::npos && space != std::string::npos && dash < space &&
        line.find_first_not_of("0123456789abcdef") == dash) {
      start = std::stoull(line.substr(0, dash), nullptr, 16);
      end = std::stoull(line.substr(dash + 1, space - dash - 1), nullptr, 16);
    }
  }
  return total;
}

// Runs `body` in a child with GRADER_HUGE_PAGES as given (nullptr: unset); its exit status.
template <typename Body>
int in_child(const char* huge_pages, Body body) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (huge_pages)
      setenv("GRADER_HUGE_PAGES", huge_pages, 1);
    else
      unsetenv("GRADER_HUGE_PAGES");
    _exit(body());
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

bool transparent_huge_pages_exist() {
  return std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled");
}

// A test binary run whole may have opened a session (and tuned the heap) before these run;
// ctest runs each test in a process of its own.
#define SKIP_IF_TUNED_ALREADY() \
  if (bytes_advised_huge() > 0) GTEST_SKIP() << "this process tuned its heap before the test"

TEST(Heap, TuningAsksForHugePagesOnTheHeapsReservedTop) {
  if (!transparent_huge_pages_exist()) GTEST_SKIP() << "this kernel has no transparent huge pages";
  SKIP_IF_TUNED_ALREADY();
  const std::size_t before = bytes_advised_huge();
  EXPECT_EQ(in_child(nullptr,
                     [before] {
                       tune_heap();
                       tune_heap();  // once per process
                       if (!heap_has_huge_pages()) return 1;
                       // Most of the reserve is advised (its ends are rounded in to 2 MiB).
                       if (bytes_advised_huge() < before + kHugeHeapBytes - (std::size_t{4} << 20)) return 2;
                       // The reserve is free again: a block of it can be had and used.
                       void* block = std::malloc(std::size_t{40} << 20);
                       if (block == nullptr) return 3;
                       static_cast<volatile char*>(block)[12345] = 1;
                       std::free(block);
                       return 0;
                     }),
            0);
}

TEST(Heap, GraderHugePagesZeroTurnsHugePagesOff) {
  SKIP_IF_TUNED_ALREADY();
  const std::size_t before = bytes_advised_huge();
  EXPECT_EQ(in_child("0",
                     [before] {
                       tune_heap();
                       if (heap_has_huge_pages()) return 1;
                       return bytes_advised_huge() == before ? 0 : 2;
                     }),
            0);
}

// How many arenas glibc's malloc has made in this process (malloc_info: one <heap nr="..."> each).
int arenas() {
  char* text = nullptr;
  std::size_t size = 0;
  FILE* out = open_memstream(&text, &size);
  malloc_info(0, out);
  std::fclose(out);
  int count = 0;
  for (const char* at = text; (at = std::strstr(at, "<heap nr=")) != nullptr; ++at) ++count;
  std::free(text);
  return count;
}

// The session judges on a thread of its own (session/session.cpp): what that thread allocates
// comes from the same tuned heap, not from an arena of its own that is neither kept nor huge
// (a fresh check measured 20 ms slower with one).
TEST(Heap, OtherThreadsAllocateFromTheTunedHeapToo) {
  SKIP_IF_TUNED_ALREADY();
  EXPECT_EQ(in_child(nullptr,
                     [] {
                       tune_heap();
                       std::thread other([] {
                         void* block = std::malloc(std::size_t{1} << 20);
                         static_cast<volatile char*>(block)[4321] = 1;
                         std::free(block);
                         void* small = std::malloc(100);
                         static_cast<volatile char*>(small)[7] = 1;
                         std::free(small);
                       });
                       other.join();
                       return arenas() == 1 ? 0 : 1;
                     }),
            0);
}

}  // namespace
}  // namespace grader
