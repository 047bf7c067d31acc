// Renders of the grader's own programs (the reference, its perturbations, library mistakes)
// kept on disk, so no reference is rendered twice across a class or across runs. A render is a
// pure function of what goes in: the key hashes the shader sources, the mesh, every uniform
// value, the size and the renderer (GPU, driver and version), so a change of any of them misses
// and nothing needs invalidating by hand. Entries are written to a temporary file and renamed:
// parallel workers never see half an entry, and a damaged entry is ignored and rewritten.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/uniforms.h"
#include "scene/mesh.h"

namespace grader::runner {

// A 128-bit content hash, built up from parts.
class CacheKey {
 public:
  CacheKey& add(const void* data, std::size_t size);
  CacheKey& add(const std::string& text);
  CacheKey& add(std::int64_t value);
  CacheKey& add(const scene::Mesh& mesh);
  CacheKey& add(const UniformSet& uniforms);
  std::string hex() const;

 private:
  std::uint64_t a_ = 0xcbf29ce484222325ull;  // FNV-1a
  std::uint64_t b_ = 0x84222325cbf29ce4ull;  // FNV-1a from another start, mixed differently
};

class RenderCache {
 public:
  // `dir` empty: the cache is off. default_dir(): $GRADER_CACHE_DIR, else
  // $XDG_CACHE_HOME/shader-grader, else ~/.cache/shader-grader.
  explicit RenderCache(std::string dir) : dir_(std::move(dir)) {}
  static std::string default_dir();
  bool enabled() const { return !dir_.empty(); }

  std::optional<Image> load_image(const CacheKey& key) const;
  void store_image(const CacheKey& key, const Image& image) const;
  std::optional<std::vector<float>> load_floats(const CacheKey& key) const;
  void store_floats(const CacheKey& key, const std::vector<float>& values) const;
  // A short text derived from renders (the declared-model warning: session/model_fit.h).
  std::optional<std::string> load_text(const CacheKey& key) const;
  void store_text(const CacheKey& key, const std::string& text) const;

  // Keeps the cache under `max_bytes`: removes the entries used longest ago (a hit renews an
  // entry, at most once an hour) until it is under three quarters of it. Scans at most once an
  // hour; returns how many entries it removed.
  std::size_t trim(std::uintmax_t max_bytes) const;
  // $GRADER_CACHE_MAX_MB, default 2048.
  static std::uintmax_t default_max_bytes();

  std::size_t hits() const { return hits_; }
  std::size_t misses() const { return misses_; }

 private:
  std::string path(const CacheKey& key, const char* kind) const;
  // An entry's file opened at its start, with its size and when it was last marked used;
  // nothing when it is absent (a miss). Closed with the object.
  struct OpenEntry {
    int fd = -1;
    std::size_t size = 0;
    std::int64_t used_seconds = 0;  // its modification time
    OpenEntry() = default;
    OpenEntry(OpenEntry&& other) noexcept;
    OpenEntry& operator=(OpenEntry&&) = delete;
    ~OpenEntry();
    // Exactly `count` bytes into `to`; false when the file ends first or cannot be read.
    bool read(void* to, std::size_t count) const;
  };
  std::optional<OpenEntry> open(const CacheKey& key, const char* kind) const;
  // Marks an entry read in full as used now, so that trim() drops it last: at most once an hour
  // (trim() looks at most once an hour, and a hit must not write to the disk each time).
  static void touch(const OpenEntry& entry);
  void write(const CacheKey& key, const char* kind, const std::string& bytes) const;

  std::string dir_;
  mutable std::size_t hits_ = 0, misses_ = 0;
};

}  // namespace grader::runner
