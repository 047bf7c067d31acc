#include "core/heap.h"

#include <malloc.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace grader {
namespace {

std::atomic<bool> huge_pages{false};

constexpr int kTrimThreshold = 256 << 20;  // freed memory kept, up to this much
// Freed at once, the reserve must stay in the heap, which it does only below the threshold.
static_assert(kHugeHeapBytes < static_cast<std::size_t>(kTrimThreshold));

bool huge_pages_wanted() {
  const char* value = std::getenv("GRADER_HUGE_PAGES");
  return value == nullptr || std::strcmp(value, "0") != 0;
}

// Grows the heap by kHugeHeapBytes without touching it (blocks below the mmap threshold come
// from the heap, one after the other), advises huge pages on that range, and frees it again:
// the range stays the heap's top, untouched, and what is allocated there later is faulted in
// as huge pages. glibc's own switch for this (the tunable glibc.malloc.hugetlb=1) is read only
// from the environment at start-up, too late for a program to set for itself.
bool reserve_huge_heap() {
  constexpr std::size_t kBlock = std::size_t{32} << 20;
  constexpr std::size_t kBlocks = kHugeHeapBytes / kBlock;
  std::array<void*, kBlocks> blocks{};
  for (void*& block : blocks) block = std::malloc(kBlock);
  bool advised = false;
  if (std::all_of(blocks.begin(), blocks.end(), [](void* b) { return b != nullptr; })) {
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
    std::uintptr_t low = reinterpret_cast<std::uintptr_t>(blocks.front());
    std::uintptr_t high = reinterpret_cast<std::uintptr_t>(blocks.back()) + kBlock;
    low = (low + kHuge - 1) & ~(kHuge - 1);
    high &= ~(kHuge - 1);
    // The blocks lie one after the other in the heap; should they not, the advice still applies
    // to whatever of the range is mapped (madvise reports the holes as ENOMEM).
    if (high > low) advised = madvise(reinterpret_cast<void*>(low), high - low, MADV_HUGEPAGE) == 0;
  }
  for (void* block : blocks) std::free(block);
  return advised;
}

}  // namespace

void tune_heap() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
    mallopt(M_MMAP_THRESHOLD, 64 << 20);  // serve blocks below 64 MiB from the heap
    // Every thread allocates from this one heap (the session's judging thread, glslang's first
    // parse, llvmpipe's own): an arena of a thread's own is neither kept by the threshold above
    // nor huge, and its first use faulted in 4 KiB pages (a fresh check, 20 ms).
    mallopt(M_ARENA_MAX, 1);
    if (huge_pages_wanted()) huge_pages = reserve_huge_heap();
  });
}

bool heap_has_huge_pages() { return huge_pages; }

}  // namespace grader
