// How often one client may ask for a check: a bucket of `burst` checks per client (its address),
// filled again at `per_minute`. A client past its rate is told when it may ask again.
#pragma once

#include <algorithm>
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
  // How many clients it remembers.
  std::size_t clients() {
    std::lock_guard lock(mutex_);
    return buckets_.size();
  }

 private:
  struct Bucket {
    double tokens = 0;
    Clock::time_point at;
  };
  // Buckets refilled to the brim are forgotten once there are many (then again once there are
  // twice as many as were kept, so that the sweeps cost little each); past kForgetAll every
  // bucket is: a flood of new addresses holds no memory, and costs the clients their limits
  // for a moment, not the server its memory.
  static constexpr std::size_t kForgetAbove = 4096, kForgetAll = 1 << 16;
  void forget_full(Clock::time_point now);
  std::size_t sweep_at_ = kForgetAbove;

  double per_minute_, burst_;
  std::mutex mutex_;
  std::map<std::string, Bucket> buckets_;
};

}  // namespace grader::serve
