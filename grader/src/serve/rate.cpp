#include "serve/rate.h"

#include <cmath>

namespace grader::serve {

void RateLimiter::forget_full(Clock::time_point now) {
  for (auto it = buckets_.begin(); it != buckets_.end();) {
    const double minutes = std::chrono::duration<double>(now - it->second.at).count() / 60;
    if (it->second.tokens + minutes * per_minute_ >= burst_)
      it = buckets_.erase(it);
    else
      ++it;
  }
  if (buckets_.size() > kForgetAll) buckets_.clear();
  sweep_at_ = std::max(kForgetAbove, 2 * buckets_.size());
}

std::optional<int> RateLimiter::take(const std::string& client, Clock::time_point now) {
  if (per_minute_ <= 0) return std::nullopt;
  std::lock_guard lock(mutex_);
  if (buckets_.size() > sweep_at_) forget_full(now);
  auto [it, fresh] = buckets_.try_emplace(client, Bucket{burst_, now});
  Bucket& b = it->second;
  if (!fresh) {
    const double minutes = std::max(0.0, std::chrono::duration<double>(now - b.at).count() / 60);
    b.tokens = std::min(burst_, b.tokens + minutes * per_minute_);
    b.at = now;
  }
  if (b.tokens >= 1) {
    b.tokens -= 1;
    return std::nullopt;
  }
  return std::max(1, static_cast<int>(std::ceil((1 - b.tokens) * 60 / per_minute_)));
}

}  // namespace grader::serve
