#include "core/input_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace grader {

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "is a folder, not a file";
  if (S_ISFIFO(mode)) return "is a named pipe (FIFO), not a file";
  if (S_ISCHR(mode)) return "is a character device (such as /dev/zero), not a file";
  if (S_ISBLK(mode)) return "is a block device, not a file";
  if (S_ISSOCK(mode)) return "is a socket, not a file";
  return S_ISREG(mode) ? "" : "is not a regular file";
}

std::string megabytes(std::uintmax_t bytes) {
  char text[32];
  if (bytes >= (1u << 20))
    std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1u << 20));
  else if (bytes >= (1u << 10))
    std::snprintf(text, sizeof text, "%.1f KiB", static_cast<double>(bytes) / (1u << 10));
  else
    std::snprintf(text, sizeof text, "%ju bytes", bytes);
  std::string out = text;
  if (const auto point = out.find(".0 "); point != std::string::npos) out.erase(point, 2);  // "1 MiB"
  return out;
}

}  // namespace

std::string not_a_regular_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) {
      struct stat link {};
      return ::lstat(path.c_str(), &link) == 0 ? "is a link to something that does not exist"
                                               : "does not exist";
    }
    return std::string("cannot be read: ") + std::strerror(errno);
  }
  return kind_of(st.st_mode);
}

Result<std::string> read_input_file(const std::string& path, std::uintmax_t max_bytes,
                                    const std::string& what) {
  const SourceLoc where{path, 0, 0};
  if (std::string kind = not_a_regular_file(path); !kind.empty())
    return fail(where, "the " + what + " " + kind);
  // O_NONBLOCK: should a FIFO take the file's place after the check above, open does not wait
  // for a writer; fstat below then refuses it.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return fail(where, "cannot open the " + what + ": " + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail(where, "cannot read the " + what + ": " + std::strerror(errno));
  if (std::string kind = kind_of(st.st_mode); !kind.empty()) return fail(where, "the " + what + " " + kind);
  if (static_cast<std::uintmax_t>(st.st_size) > max_bytes)
    return fail(where, "the " + what + " is " + megabytes(static_cast<std::uintmax_t>(st.st_size)) +
                           " long; the grader reads at most " + megabytes(max_bytes));
  std::string text;
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail(where, "cannot read the " + what + ": " + std::strerror(errno));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > max_bytes)  // it grew while being read
      return fail(where, "the " + what + " is longer than the " + megabytes(max_bytes) + " the grader reads");
  }
  return text;
}

}  // namespace grader
