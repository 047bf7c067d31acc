// How often one client may ask for a check: a bucket of `burst` checks per client (its address),
// filled again at `per_minute`. A client past its rate is told when it may ask again.
#pragma once

#include <chrono>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace grader::serve {

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  // per_minute <= 0: no limit.
  RateLimiter(double per_minute, double burst) : per_minute_(per_minute), burst_(std::max(1.0, burst)) {}

  // Takes one check from `client`'s bucket. Returns nullopt when it may go ahead, else the
  // seconds until it may (at least 1).
  std::optional<int> take(const std::string& client, Clock::time_point now = Clock::now());

 private:
  struct Bucket {
    double tokens = 0;
    Clock::time_point at;
  };
  // Buckets refilled to the brim are forgotten once there are many: a flood of new addresses
  // holds no memory.
  static constexpr std::size_t kForgetAbove = 4096;
  void forget_full(Clock::time_point now);

  double per_minute_, burst_;
  std::mutex mutex_;
  std::map<std::string, Bucket> buckets_;
};

}  // namespace grader::serve
