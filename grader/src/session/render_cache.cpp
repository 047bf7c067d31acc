#include "session/render_cache.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'G', 'R', 'C', 'A', 'C', 'H', 'E', '1'};

// How often trim() looks, and so how fresh an entry's mark of use needs to be (touch).
constexpr std::chrono::seconds kTrimInterval = std::chrono::hours(1);

}  // namespace

CacheKey& CacheKey::add(const void* data, std::size_t size) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    a_ = (a_ ^ bytes[i]) * 0x100000001b3ull;
    b_ = (b_ ^ (bytes[i] + 0x9e)) * 0x100000001b3ull;
    b_ ^= b_ >> 29;
  }
  // The length goes in too, so parts cannot run into each other.
  const std::uint64_t length = size;
  const auto* l = reinterpret_cast<const unsigned char*>(&length);
  for (std::size_t i = 0; i < sizeof length; ++i) a_ = (a_ ^ l[i]) * 0x100000001b3ull;
  return *this;
}

CacheKey& CacheKey::add(const std::string& text) { return add(text.data(), text.size()); }
CacheKey& CacheKey::add(std::int64_t value) { return add(&value, sizeof value); }

CacheKey& CacheKey::add(const scene::Mesh& mesh) {
  add(mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
  add(mesh.normals.data(), mesh.normals.size() * sizeof(glm::vec3));
  add(mesh.texcoords.data(), mesh.texcoords.size() * sizeof(glm::vec2));
  add(mesh.tangents.data(), mesh.tangents.size() * sizeof(glm::vec4));
  return add(mesh.indices.data(), mesh.indices.size() * sizeof(std::uint32_t));
}

CacheKey& CacheKey::add(const UniformSet& uniforms) {
  for (const UniformValue& u : uniforms) {
    add(u.name);
    add(static_cast<std::int64_t>(u.value.index()));
    std::visit(
        [&](const auto& value) {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, float> || std::is_same_v<T, int>)
            add(&value, sizeof value);
          else
            add(glm::value_ptr(value), sizeof(T));
        },
        u.value);
  }
  return *this;
}

std::string CacheKey::hex() const {
  char text[33];
  std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(a_),
                static_cast<unsigned long long>(b_));
  return text;
}

std::string RenderCache::default_dir() {
  if (const char* dir = std::getenv("GRADER_CACHE_DIR"); dir && *dir) return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    return std::string(xdg) + "/shader-grader";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::string(home) + "/.cache/shader-grader";
  return "";
}

std::string RenderCache::path(const CacheKey& key, const char* kind) const {
  const std::string hex = key.hex();
  return dir_ + "/" + hex.substr(0, 2) + "/" + hex + "." + kind;
}

RenderCache::OpenEntry::OpenEntry(OpenEntry&& other) noexcept
    : fd(std::exchange(other.fd, -1)), size(other.size), used_seconds(other.used_seconds) {}

RenderCache::OpenEntry::~OpenEntry() {
  if (fd >= 0) ::close(fd);
}

bool RenderCache::OpenEntry::read(void* to, std::size_t count) const {
  auto* at = static_cast<char*>(to);
  while (count > 0) {
    const ssize_t got = ::read(fd, at, count);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    at += got;
    count -= static_cast<std::size_t>(got);
  }
  return true;
}

// POSIX calls, not a stream: a hit is read straight into its pixels, with no stream buffer
// between (a 128 px entry from the page cache: 32 us through an ifstream, 27 us so).
std::optional<RenderCache::OpenEntry> RenderCache::open(const CacheKey& key, const char* kind) const {
  if (!enabled()) return std::nullopt;
  OpenEntry entry;
  entry.fd = ::open(path(key, kind).c_str(), O_RDONLY | O_CLOEXEC);
  struct stat status {};
  if (entry.fd < 0 || ::fstat(entry.fd, &status) != 0 || !S_ISREG(status.st_mode)) {
    ++misses_;
    return std::nullopt;
  }
  entry.size = static_cast<std::size_t>(status.st_size);
  entry.used_seconds = static_cast<std::int64_t>(status.st_mtim.tv_sec);
  return entry;
}

void RenderCache::touch(const OpenEntry& entry) {
  struct timespec now {};
  ::clock_gettime(CLOCK_REALTIME, &now);
  if (now.tv_sec - entry.used_seconds < kTrimInterval.count()) return;
  ::futimens(entry.fd, nullptr);  // now; a cache that cannot be marked is only trimmed sooner
}

std::uintmax_t RenderCache::default_max_bytes() {
  if (const char* mb = std::getenv("GRADER_CACHE_MAX_MB"); mb && *mb) {
    char* end = nullptr;
    const unsigned long long value = std::strtoull(mb, &end, 10);
    if (end != mb && *end == '\0') return static_cast<std::uintmax_t>(value) << 20;
  }
  return std::uintmax_t{2048} << 20;
}

std::size_t RenderCache::trim(std::uintmax_t max_bytes) const {
  if (!enabled()) return 0;
  std::error_code ec;
  const fs::path marker = fs::path(dir_) / ".last-trim";
  const auto now = fs::file_time_type::clock::now();
  if (fs::exists(marker, ec) && now - fs::last_write_time(marker, ec) < kTrimInterval) return 0;
  fs::create_directories(dir_, ec);
  std::ofstream(marker, std::ios::trunc) << "";
  struct Entry {
    fs::file_time_type used;
    std::uintmax_t size;
    fs::path path;
  };
  std::vector<Entry> entries;
  std::uintmax_t total = 0;
  for (auto it = fs::recursive_directory_iterator(dir_, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_regular_file(ec) || it->path() == marker) continue;
    const std::uintmax_t size = it->file_size(ec);
    entries.push_back({it->last_write_time(ec), size, it->path()});
    total += size;
  }
  if (total <= max_bytes) return 0;
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.used < b.used; });
  std::size_t removed = 0;
  for (const Entry& entry : entries) {
    if (total <= max_bytes / 4 * 3) break;
    if (fs::remove(entry.path, ec)) {
      total -= entry.size;
      ++removed;
    }
  }
  return removed;
}

void RenderCache::write(const CacheKey& key, const char* kind, const std::string& bytes) const {
  if (!enabled()) return;
  const std::string target = path(key, kind);
  std::error_code ec;
  fs::create_directories(fs::path(target).parent_path(), ec);
  if (ec) return;  // a cache that cannot be written is only slower
  std::random_device random;
  const std::string temporary =
      target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(random());
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out) {
      fs::remove(temporary, ec);
      return;
    }
  }
  fs::rename(temporary, target, ec);
  if (ec) fs::remove(temporary, ec);
}

std::optional<Image> RenderCache::load_image(const CacheKey& key) const {
  // Straight into the image's own pixels: no copy of the file in between.
  std::optional<OpenEntry> entry = open(key, "image");
  if (!entry) return std::nullopt;
  char magic[sizeof kMagic];
  std::int32_t size[2];
  const std::size_t header = sizeof magic + sizeof size;
  if (entry->size < header || !entry->read(magic, sizeof magic) || !entry->read(size, sizeof size) ||
      std::memcmp(magic, kMagic, sizeof kMagic) != 0 || size[0] <= 0 || size[1] <= 0 || size[0] > 8192 ||
      size[1] > 8192) {
    ++misses_;
    return std::nullopt;
  }
  Image image(size[0], size[1]);
  const std::size_t colour = image.rgba.size() * sizeof(float);
  if (entry->size != header + colour + image.covered.size() || !entry->read(image.rgba.data(), colour) ||
      !entry->read(image.covered.data(), image.covered.size())) {
    ++misses_;  // damaged or cut short: render again
    return std::nullopt;
  }
  touch(*entry);
  ++hits_;
  return image;
}

void RenderCache::store_image(const CacheKey& key, const Image& image) const {
  std::string bytes(kMagic, sizeof kMagic);
  const std::int32_t size[2] = {image.width, image.height};
  bytes.append(reinterpret_cast<const char*>(size), sizeof size);
  bytes.append(reinterpret_cast<const char*>(image.rgba.data()), image.rgba.size() * sizeof(float));
  bytes.append(reinterpret_cast<const char*>(image.covered.data()), image.covered.size());
  write(key, "image", bytes);
}

std::optional<std::vector<float>> RenderCache::load_floats(const CacheKey& key) const {
  // Straight into the values, as load_image does.
  std::optional<OpenEntry> entry = open(key, "floats");
  if (!entry) return std::nullopt;
  char magic[sizeof kMagic];
  if (entry->size < sizeof magic || (entry->size - sizeof magic) % sizeof(float) != 0 ||
      !entry->read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
    ++misses_;
    return std::nullopt;
  }
  std::vector<float> values((entry->size - sizeof magic) / sizeof(float));
  if (!entry->read(values.data(), values.size() * sizeof(float))) {
    ++misses_;
    return std::nullopt;
  }
  touch(*entry);
  ++hits_;
  return values;
}

void RenderCache::store_floats(const CacheKey& key, const std::vector<float>& values) const {
  std::string bytes(kMagic, sizeof kMagic);
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  write(key, "floats", bytes);
}

std::optional<std::string> RenderCache::load_text(const CacheKey& key) const {
  std::optional<OpenEntry> entry = open(key, "text");
  if (!entry) return std::nullopt;
  std::string bytes(entry->size, '\0');
  if (entry->size < sizeof kMagic || !entry->read(bytes.data(), bytes.size()) ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    ++misses_;
    return std::nullopt;
  }
  touch(*entry);
  ++hits_;
  return bytes.substr(sizeof kMagic);
}

void RenderCache::store_text(const CacheKey& key, const std::string& text) const {
  write(key, "text", std::string(kMagic, sizeof kMagic) + text);
}

}  // namespace grader::runner
