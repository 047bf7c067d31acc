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
#include <memory>
#include <mutex>
#include <string>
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

// One request: width, height, the path's length, the flags; the path; width x height x 3
// floats. The reply: 0 or not, the message's length, the bytes' length; the message; the
// bytes. With kReturnBytes there is no path: the image is encoded as a PNG in memory
// (report::encode_png) and its bytes come back in the reply instead of going to a file.
constexpr std::uint32_t kReturnBytes = 1;
struct RequestHeader {
  std::int32_t width = 0, height = 0;
  std::uint32_t path_size = 0;
  std::uint32_t flags = 0;
};
struct ReplyHeader {
  std::int32_t status = 0;
  std::uint32_t message_size = 0;
  std::uint32_t bytes_size = 0;
};
// The largest picture a request holds, and the most bytes a reply does.
constexpr std::int32_t kMostPixelsAcross = 16384;
constexpr std::uint32_t kMostReplyBytes = 1u << 30;

// The worker's end of its connection: one descriptor, shared by its files and its in-memory
// pictures (which may be asked for from different threads), one request on it at a time.
struct Connection {
  explicit Connection(int descriptor) : fd(descriptor) {}
  ~Connection() { ::close(fd); }  // once neither encoder holds it
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  const int fd;
  std::mutex turn;
};

// The worker's side: has the writer encode one image, to `path` or, with `bytes`, into memory
// (kReturnBytes: `path` is then empty), and waits for its answer.
Result<void> send_request(Connection& connection, const std::string& path, int width, int height,
                          const std::vector<float>& rgb, std::string* bytes) {
  if (width <= 0 || height <= 0 || width > kMostPixelsAcross || height > kMostPixelsAcross ||
      rgb.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3)
    return fail("cannot encode a " + std::to_string(width) + " x " + std::to_string(height) +
                " picture from " + std::to_string(rgb.size()) + " values");
  RequestHeader header;
  header.width = width;
  header.height = height;
  header.path_size = static_cast<std::uint32_t>(path.size());
  header.flags = bytes != nullptr ? kReturnBytes : 0;
  const std::lock_guard<std::mutex> hold(connection.turn);
  const int socket = connection.fd;
  ReplyHeader reply;
  std::string message, data;
  if (send_all(socket, &header, sizeof header) && send_all(socket, path.data(), path.size()) &&
      send_all(socket, rgb.data(), rgb.size() * sizeof(float)) && receive_all(socket, &reply, sizeof reply) &&
      reply.message_size < (1u << 16) && reply.bytes_size <= kMostReplyBytes) {
    message.resize(reply.message_size);
    data.resize(reply.bytes_size);
    if (receive_all(socket, message.data(), message.size()) &&
        receive_all(socket, data.data(), data.size())) {
      if (reply.status != 0) return fail(message);
      if (bytes != nullptr) *bytes = std::move(data);
      return {};
    }
  }
  return fail(std::string("the image writer process is gone"));
}

// The writer's side: encodes the images asked for on `socket` until it closes.
void serve_requests(int socket) {
  for (;;) {
    RequestHeader header;
    if (!receive_all(socket, &header, sizeof header)) return;
    const bool in_memory = header.flags == kReturnBytes;
    if (header.width <= 0 || header.height <= 0 || header.width > kMostPixelsAcross ||
        header.height > kMostPixelsAcross || (header.flags != 0 && !in_memory) ||
        (in_memory ? header.path_size != 0 : header.path_size == 0) || header.path_size > 4096)
      return;  // not a request of ours
    std::string path(header.path_size, '\0');
    std::vector<float> rgb(static_cast<std::size_t>(header.width) * static_cast<std::size_t>(header.height) *
                           3);
    if (!receive_all(socket, path.data(), path.size()) ||
        !receive_all(socket, rgb.data(), rgb.size() * sizeof(float)))
      return;
    Result<std::string> encoded = std::string();
    if (in_memory) {
      encoded = report::encode_png(header.width, header.height, rgb);
      if (encoded && encoded->size() > kMostReplyBytes)
        encoded = fail("the encoded picture is too large to send back");
    } else if (auto written = report::encode_image(path, header.width, header.height, rgb); !written) {
      encoded = std::unexpected(written.error());
    }
    const std::string message = encoded ? std::string() : format_problem(encoded.error());
    const std::string bytes = encoded ? std::move(*encoded) : std::string();
    ReplyHeader reply;
    reply.status = encoded ? 0 : 1;
    reply.message_size = static_cast<std::uint32_t>(message.size());
    reply.bytes_size = static_cast<std::uint32_t>(bytes.size());
    if (!send_all(socket, &reply, sizeof reply) || !send_all(socket, message.data(), message.size()) ||
        !send_all(socket, bytes.data(), bytes.size()))
      return;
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
  if (!use(name_)) return false;
  ::close(listener_);  // a worker never accepts
  return true;
}

bool ImageWriter::use(const std::string& name) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  socklen_t length = 0;
  const sockaddr_un address = address_of(name, length);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), length) != 0) {
    ::close(fd);
    return false;
  }
  // The descriptor stays open while either encoder is set: every image goes through it.
  auto connection = std::make_shared<Connection>(fd);
  report::set_image_encoder(
      [connection](const std::string& path, int width, int height, const std::vector<float>& rgb) {
        return send_request(*connection, path, width, height, rgb, nullptr);
      });
  report::set_png_encoder(
      [connection](int width, int height, const std::vector<float>& rgb) -> Result<std::string> {
        std::string bytes;
        if (auto sent = send_request(*connection, "", width, height, rgb, &bytes); !sent)
          return std::unexpected(sent.error());
        return bytes;
      });
  return true;
}

}  // namespace grader::runner
