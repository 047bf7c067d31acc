#include "classroom/image_writer.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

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

bool send_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::send(fd, p, size, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

bool receive_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::recv(fd, p, size, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= static_cast<std::size_t>(n);
  }
  return true;
}

// One request: width, height, the path's length; the path; width x height x 3 floats. The
// reply: 0 or not, the message's length; the message.
struct RequestHeader {
  std::int32_t width = 0, height = 0;
  std::uint32_t path_size = 0;
};
struct ReplyHeader {
  std::int32_t status = 0;
  std::uint32_t message_size = 0;
};

// The worker's side: has the writer on `socket` encode one file and waits for its answer.
Result<void> send_request(int socket, const std::string& path, int width, int height,
                          const std::vector<float>& rgb) {
  RequestHeader header;
  header.width = width;
  header.height = height;
  header.path_size = static_cast<std::uint32_t>(path.size());
  ReplyHeader reply;
  std::string message;
  if (send_all(socket, &header, sizeof header) && send_all(socket, path.data(), path.size()) &&
      send_all(socket, rgb.data(), rgb.size() * sizeof(float)) && receive_all(socket, &reply, sizeof reply) &&
      reply.message_size < (1u << 16)) {
    message.resize(reply.message_size);
    if (receive_all(socket, message.data(), message.size())) {
      if (reply.status == 0) return {};
      return fail(message);
    }
  }
  return fail(std::string("the image writer process is gone"));
}

// The writer's side: encodes the files asked for on `socket` until it closes.
void serve_requests(int socket) {
  for (;;) {
    RequestHeader header;
    if (!receive_all(socket, &header, sizeof header)) return;
    if (header.width <= 0 || header.height <= 0 || header.width > 16384 || header.height > 16384 ||
        header.path_size == 0 || header.path_size > 4096)
      return;  // not a request of ours
    std::string path(header.path_size, '\0');
    std::vector<float> rgb(static_cast<std::size_t>(header.width) * static_cast<std::size_t>(header.height) *
                           3);
    if (!receive_all(socket, path.data(), path.size()) ||
        !receive_all(socket, rgb.data(), rgb.size() * sizeof(float)))
      return;
    const auto written = report::encode_image(path, header.width, header.height, rgb);
    const std::string message = written ? std::string() : format_problem(written.error());
    ReplyHeader reply;
    reply.status = written ? 0 : 1;
    reply.message_size = static_cast<std::uint32_t>(message.size());
    if (!send_all(socket, &reply, sizeof reply) || !send_all(socket, message.data(), message.size())) return;
  }
}

}  // namespace

Result<std::unique_ptr<ImageWriter>> ImageWriter::start() {
  static std::atomic<int> count{0};
  const std::string name =
      "shader-grader-images-" + std::to_string(::getpid()) + "-" + std::to_string(count++);
  const int listener = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listener < 0) return fail(std::string("socket: ") + std::strerror(errno));
  socklen_t length = 0;
  const sockaddr_un address = address_of(name, length);
  if (::bind(listener, reinterpret_cast<const sockaddr*>(&address), length) != 0 ||
      ::listen(listener, 64) != 0) {
    const std::string error = std::string("cannot listen for the image writer: ") + std::strerror(errno);
    ::close(listener);
    return fail(error);
  }
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(listener);
    return fail(std::string("cannot start the image writer: ") + std::strerror(errno));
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
        serve_requests(connection);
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
  // The descriptor stays open for the rest of this process: every image goes through it.
  report::set_image_encoder(
      [fd](const std::string& path, int width, int height, const std::vector<float>& rgb) {
        return send_request(fd, path, width, height, rgb);
      });
  return true;
}

}  // namespace grader::runner
