// The process's heap, tuned once for rendering with llvmpipe (docs/platform.md section 5).
#pragma once

#include <cstddef>

namespace grader {

// Keeps freed memory in the process (llvmpipe frees and takes again large blocks every draw)
// and, unless GRADER_HUGE_PAGES=0, asks the kernel for transparent huge pages on the first
// kHugeHeapBytes of the heap, so that the memory a check touches for the first time is faulted
// in 2 MiB at a time rather than 4 KiB; every thread allocates from that one heap (no arena of
// its own). Safe to call any number of times, from any thread.
void tune_heap();

// How much of the heap tune_heap() asks huge pages for. Below the trim threshold (256 MiB), so
// that freeing it leaves it in the heap.
inline constexpr std::size_t kHugeHeapBytes = std::size_t{224} << 20;

// Whether tune_heap() asked for huge pages (false before it ran, when turned off, or when the
// kernel refused the advice).
bool heap_has_huge_pages();

}  // namespace grader
