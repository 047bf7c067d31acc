#include "session/task_digest.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "session/render_cache.h"

namespace grader::runner {

namespace fs = std::filesystem;

// Every file of the task's folder (task.toml, the mistake library), of the reference and each
// mesh file, by path relative to its folder and content.
std::string task_digest(const spec::Task& task) {
  CacheKey digest;  // the render cache's content hash
  auto add_file = [&](const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    digest.add(text.str());
  };
  auto add_tree = [&](const std::string& folder) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(folder, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
      if (it->is_regular_file(ec)) files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      digest.add(file.lexically_relative(folder).string());
      add_file(file);
    }
  };
  digest.add(task.name);
  add_tree(task.folder);
  add_tree(task.reference_dir);
  for (const spec::Scene& scene : task.scenes)
    if (!scene.mesh.file.empty()) add_file(scene.mesh.file);
  return digest.hex();
}

}  // namespace grader::runner
