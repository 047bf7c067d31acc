#include "core/install_paths.h"

namespace grader {

namespace fs = std::filesystem;

fs::path executable_path() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : self;
}

fs::path executable_dir() { return executable_path().parent_path(); }

fs::path data_dir() {
  const fs::path here = executable_dir();
  if (!here.empty()) {
    std::error_code ec;
    const fs::path installed = (here / GRADER_DATA_FROM_BIN).lexically_normal();
    if (fs::is_directory(installed / "tasks", ec)) return installed;
  }
  return GRADER_SOURCE_DIR;
}

fs::path installed_module_dir() {
  const fs::path here = executable_dir();
  return here.empty() ? fs::path() : (here / GRADER_MODULE_FROM_BIN).lexically_normal();
}

}  // namespace grader
