// What `grader serve` and its worker processes say to each other over two pipes: frames of a
// type byte, a length (4 bytes, little-endian) and that many bytes, which hold strings each
// with a length of its own. The worker's texts come back whole or the frame is refused: a
// worker that writes anything else has broken, and is replaced.
//   server -> worker  'O' options, first (serve/worker.h, options_frame)
//                     'C' check: the task's number, the vertex file's name and text, the
//                     fragment file's name and text, and "page" when the HTML page is wanted
//   worker -> server  'R' ready (every task it opens at start is open)
//                     'A' answer: the report as JSON, the HTML page with its pictures inlined
//                     (empty when not wanted)
//                     'E' the check could not be done (a task whose session does not open): why
//                     'F' the worker cannot start at all: why
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace grader::serve {

// The largest frame either side accepts: two shader files are at most 512 KiB, and a report with
// its pictures inlined some megabytes.
inline constexpr std::size_t kMaxFrameBytes = std::size_t{64} << 20;

struct Frame {
  char type = 0;
  std::vector<std::string> fields;
};

// The bytes of `frame`.
std::string encode_frame(const Frame& frame);

// Takes frames off the front of what has arrived. `buffer` keeps what is left of an unfinished
// frame. Returns a frame when a whole one is there; nullopt when more bytes are needed; sets
// `broken` when the bytes cannot be a frame (too long, fields that overrun it).
class FrameReader {
 public:
  void add(std::string_view bytes) { buffer_.append(bytes); }
  std::optional<Frame> next(bool& broken);
  std::size_t pending() const { return buffer_.size(); }

 private:
  std::string buffer_;
};

// Blocking helpers for the worker's side: a whole frame written (false: the pipe is gone) or read
// (nullopt: the pipe closed or the frame is broken) through `reader`, which keeps what came
// after it.
bool write_frame(int fd, const Frame& frame);
std::optional<Frame> read_frame(int fd, FrameReader& reader);

}  // namespace grader::serve
