#include "session/watch.h"

#include <filesystem>
#include <thread>
#include <utility>

namespace grader::runner {

std::string file_stamp(const std::vector<std::string>& files) {
  namespace fs = std::filesystem;
  std::string stamp;
  for (const std::string& file : files) {
    std::error_code ec;
    const auto time = fs::last_write_time(file, ec);
    stamp += ec ? "-" : std::to_string(time.time_since_epoch().count());
    stamp += "/";
    stamp += std::to_string(fs::file_size(file, ec));
  }
  return stamp;
}

void watch_files(const std::vector<std::string>& files, const std::function<void()>& grade,
                 const volatile int* stop, std::chrono::milliseconds interval) {
  std::string seen;
  while (!*stop) {
    if (std::string now = file_stamp(files); now != seen) {
      seen = std::move(now);
      grade();
    }
    std::this_thread::sleep_for(interval);
  }
}

}  // namespace grader::runner
