#include "serve/protocol.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace grader::serve {
namespace {

void put_u32(std::string& out, std::uint32_t value) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

std::uint32_t get_u32(const char* p) {
  std::uint32_t value = 0;
  for (int i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return value;
}

constexpr std::size_t kHeader = 5;  // type and length

// The fields of a frame's payload; nullopt when they do not fill it exactly.
std::optional<std::vector<std::string>> split_fields(std::string_view payload) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (at < payload.size()) {
    if (payload.size() - at < 4) return std::nullopt;
    const std::uint32_t size = get_u32(payload.data() + at);
    at += 4;
    if (size > payload.size() - at) return std::nullopt;
    fields.emplace_back(payload.substr(at, size));
    at += size;
  }
  return fields;
}

}  // namespace

std::string encode_frame(const Frame& frame) {
  std::string payload;
  for (const std::string& field : frame.fields) {
    put_u32(payload, static_cast<std::uint32_t>(field.size()));
    payload += field;
  }
  std::string out(1, frame.type);
  put_u32(out, static_cast<std::uint32_t>(payload.size()));
  return out + payload;
}

std::optional<Frame> FrameReader::next(bool& broken) {
  broken = false;
  if (buffer_.size() < kHeader) return std::nullopt;
  const std::uint32_t size = get_u32(buffer_.data() + 1);
  if (size > kMaxFrameBytes) {
    broken = true;
    return std::nullopt;
  }
  if (buffer_.size() - kHeader < size) return std::nullopt;
  auto fields = split_fields(std::string_view(buffer_).substr(kHeader, size));
  if (!fields) {
    broken = true;
    return std::nullopt;
  }
  Frame frame{buffer_[0], std::move(*fields)};
  buffer_.erase(0, kHeader + size);
  return frame;
}

bool write_frame(int fd, const Frame& frame) {
  const std::string bytes = encode_frame(frame);
  std::size_t at = 0;
  while (at < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + at, bytes.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += static_cast<std::size_t>(n);
  }
  return true;
}

std::optional<Frame> read_frame(int fd, FrameReader& reader) {
  char chunk[65536];
  for (;;) {
    bool broken = false;
    if (auto frame = reader.next(broken)) return frame;
    if (broken) return std::nullopt;
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return std::nullopt;
    reader.add(std::string_view(chunk, static_cast<std::size_t>(n)));
  }
}

}  // namespace grader::serve
