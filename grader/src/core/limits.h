// The grader's own limits, shared by the task reader (which refuses a task the grader could not
// grade within them) and the processes that grade (which enforce them).
#pragma once

#include <cstddef>

namespace grader {

// The default memory limit of `check` and of each `grade` worker. A grading session maps about
// 0.9 GB of address space (llvmpipe on 2 cores, libraries included; each further core's render
// thread adds some 70 MB), so 4 GiB leaves room and still stops a runaway shader (a huge array,
// a compiler that unrolls without end) long before the machine runs short.
inline constexpr std::size_t kDefaultMemoryBytes = std::size_t{4096} << 20;

// What grading a task costs in address space: a base (context, driver, libraries, glslang)
// and, per scene x light setup, the float renders it keeps (full, dark, each term, their
// sensitivity renders, tolerance images) per pixel. Measured on phong (13 setups) under
// llvmpipe: at 512 px it grades within 2048 MB and not within 1536 MB; at 1024 px not within
// 4096 MB; so between 235 and 337 bytes per pixel and setup: 400 is the safe side.
inline constexpr std::size_t kBaseGradingBytes = std::size_t{1024} << 20;
inline constexpr std::size_t kBytesPerPixelAndSetup = 400;

}  // namespace grader
