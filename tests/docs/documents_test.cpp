// The repository stands on its own: every document that the code, the scripts, the task files or
// the documents themselves name exists in it, every "docs/X.md section N" they cite has that
// section, and nothing points at pages outside the repository.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "support/files.h"

using grader::support::read_file;

namespace {

namespace fs = std::filesystem;

const fs::path kRoot = GRADER_SOURCE_DIR;

// The repository's own text files: sources, scripts, task files, documents; not build folders,
// not git's, not the sample submissions and meshes (data, not documentation).
std::vector<fs::path> text_files() {
  static const std::set<std::string> extensions = {".md", ".cpp", ".h", ".toml", ".txt", ".sh", ""};
  std::vector<fs::path> out;
  for (auto it = fs::recursive_directory_iterator(kRoot); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path relative = it->path().lexically_relative(kRoot);
    const std::string top = relative.begin()->string();
    if (it->is_directory() && (top.starts_with("build") || top.starts_with(".git") || top == "out")) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || !extensions.count(it->path().extension().string())) continue;
    if (top == "submissions" && it->path().extension() != ".toml") continue;
    out.push_back(it->path());
  }
  return out;
}

int line_at(const std::string& text, std::size_t offset) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(offset), '\n'));
}

TEST(Documents, EveryDocumentTheRepositoryNamesExists) {
  const std::regex cited(R"(\bdocs/([A-Za-z0-9_-]+\.md)(?: sections? (\d+))?)");
  std::size_t citations = 0;
  for (const fs::path& file : text_files()) {
    if (file == fs::path(__FILE__)) continue;  // its comments name an example
    const std::string text = read_file(file);
    for (auto m = std::sregex_iterator(text.begin(), text.end(), cited); m != std::sregex_iterator(); ++m) {
      ++citations;
      const fs::path document = kRoot / "docs" / (*m)[1].str();
      const std::string where = file.lexically_relative(kRoot).string() + ":" +
                                std::to_string(line_at(text, static_cast<std::size_t>(m->position())));
      ASSERT_TRUE(fs::is_regular_file(document)) << where << " names " << (*m)[0] << ", which does not exist";
      if ((*m)[2].matched) {
        const std::string heading = "\n## " + (*m)[2].str() + ". ";
        EXPECT_NE(read_file(document).find(heading), std::string::npos)
            << where << " cites " << (*m)[0] << ", but " << document.filename() << " has no section "
            << (*m)[2];
      }
    }
  }
  EXPECT_GT(citations, 20u) << "the code cites the documents; finding none means this test reads nothing";
}

TEST(Documents, EveryLinkBetweenDocumentsLeadsToAFile) {
  const std::regex link(R"(\]\(([^)#:\s]+)(#[^)]*)?\))");
  std::vector<fs::path> documents = {kRoot / "README.md", kRoot / "gradescope" / "README.md"};
  for (const auto& entry : fs::directory_iterator(kRoot / "docs"))
    if (entry.path().extension() == ".md") documents.push_back(entry.path());
  for (const fs::path& document : documents) {
    if (!fs::exists(document)) continue;
    const std::string text = read_file(document);
    for (auto m = std::sregex_iterator(text.begin(), text.end(), link); m != std::sregex_iterator(); ++m) {
      const fs::path target = (document.parent_path() / (*m)[1].str()).lexically_normal();
      EXPECT_TRUE(fs::exists(target)) << document.lexically_relative(kRoot).string() << ":"
                                      << line_at(text, static_cast<std::size_t>(m->position()))
                                      << " links to " << (*m)[1] << ", which does not exist";
    }
  }
}

TEST(Documents, NothingPointsAtPagesOutsideTheRepository) {
  // The team's guidance pages live outside the repository; a clone has none of them.
  const std::regex outside(R"(\.\./shared\b|\b(CONTRACT|JUDGING|STACK|STYLE|DESIGN)\.md\b)");
  for (const fs::path& file : text_files()) {
    if (file == fs::path(__FILE__)) continue;
    const std::string text = read_file(file);
    std::smatch m;
    if (std::regex_search(text, m, outside))
      ADD_FAILURE() << file.lexically_relative(kRoot).string() << ":"
                    << line_at(text, static_cast<std::size_t>(m.position())) << " points at " << m[0]
                    << ", which is not in the repository: cite docs/ instead";
  }
}

}  // namespace
