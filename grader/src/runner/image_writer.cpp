#include "runner/image_writer.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <thread>

#include "report/images.h"

namespace grader::runner {
namespace {

// An abstract socket (Linux): a name without a file, gone when its last descriptor closes.
sockaddr_un address_of(const std::string& name, socklen_t& length) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  address.sun_path[0] = '\0';
  std::memcpy(address.sun_path + 1, name.data(), std::min(name.size(), sizeof address.sun_path - 2));
  length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  return address;
}

}  // namespace

std::expected<std::unique_ptr<ImageWriter>, std::string> ImageWriter::start() {
  static std::atomic<int> count{0};
  const std::string name =
      "shader-grader-images-" + std::to_string(::getpid()) + "-" + std::to_string(count++);
  const int listener = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listener < 0) return std::unexpected(std::string("socket: ") + std::strerror(errno));
  socklen_t length = 0;
  const sockaddr_un address = address_of(name, length);
  if (::bind(listener, reinterpret_cast<const sockaddr*>(&address), length) != 0 ||
      ::listen(listener, 64) != 0) {
    const std::string error = std::string("cannot listen for the image writer: ") + std::strerror(errno);
    ::close(listener);
    return std::unexpected(error);
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(listener);
    return std::unexpected(std::string("cannot start the image writer: ") + std::strerror(errno));
  }
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // it ends with the run, however that ends
    signal(SIGINT, SIG_IGN);           // the coordinator decides when to stop
    signal(SIGPIPE, SIG_IGN);          // a worker that dies mid-request ends only its connection
    for (;;) {
      const int connection = ::accept4(listener, nullptr, nullptr, SOCK_CLOEXEC);
      if (connection < 0) {
        if (errno == EINTR || errno == ECONNABORTED) continue;
        _exit(0);
      }
      std::thread([connection] {
        report::serve_image_requests(connection);
        ::close(connection);
      }).detach();
    }
  }
  return std::unique_ptr<ImageWriter>(new ImageWriter(pid, listener, name));
}

ImageWriter::~ImageWriter() {
  ::close(listener_);
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
}

bool ImageWriter::use() const {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  socklen_t length = 0;
  const sockaddr_un address = address_of(name_, length);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), length) != 0) {
    ::close(fd);
    return false;
  }
  ::close(listener_);  // a worker never accepts
  report::write_images_through(fd);
  return true;
}

}  // namespace grader::runner
