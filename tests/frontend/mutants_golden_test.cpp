// The mutants of every shipped task's reference, held fixed: tests/data/mutants/tasks.txt lists
// each mutant (operator, stage, place, the text replaced and its replacement, and a digest of
// the two files), as `grader mutate` grades them. A change of the generator that finds a
// mutant more or fewer, or places one elsewhere, shows here as a line of difference.
//
// To write the list anew after a deliberate change:
//   GRADER_WRITE_MUTANTS=tests/data/mutants/tasks.txt build/bin/grader_tests --gtest_filter='MutantsGolden.*'
// GRADER_MUTANTS_CORPUS=FILE writes the mutants of every folder under submissions/ and the
// tasks' mistakes (each pair taken as if it were a reference) to FILE as well: a wide sample of
// students' styles for comparing two generators by hand (`diff`), not kept in the repository.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "frontend/mutants.h"
#include "grader/grader.h"
#include "support/files.h"

using grader::support::read_file;

namespace grader::frontend {
namespace {

namespace fs = std::filesystem;

// FNV-1a, 64 bits: the same on every machine (std::hash is not).
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\\') out += "\\\\";
    else out += c;
  }
  return out;
}

// One line a mutant.
std::string listing(const std::string& label, const std::vector<Mutant>& mutants) {
  std::ostringstream out;
  for (const Mutant& m : mutants) {
    char digest[17];
    std::snprintf(digest, sizeof digest, "%016llx",
                  static_cast<unsigned long long>(fnv1a(m.vertex + '\0' + m.fragment)));
    out << label << '\t' << operator_name(m.op) << '\t' << (m.stage == 0 ? "vertex" : "fragment") << '\t'
        << m.line << ':' << m.column << '\t' << escaped(m.before) << '\t' << escaped(m.after) << '\t' << digest
        << '\n';
  }
  return out.str();
}

std::string task_listing() {
  std::string out;
  const std::string data = std::string(GRADER_SOURCE_DIR) + "/tests/data/";
  for (const std::string& name : std::vector<std::string>{"ambient", "blinn", "diffuse", "emission", "flat", "gouraud", "headlight", "phong", "point", "spot",
        data + "course-world", data + "course-colour", data + "tasks/phong-mini"}) {
    Result<spec::Task> task = load_task(name);
    EXPECT_TRUE(task.has_value()) << format_problem(task.error());
    if (!task) continue;
    const ShaderFile vertex{task->vertex_file, read_file(fs::path(task->reference_dir) / task->vertex_file)};
    const ShaderFile fragment{task->fragment_file, read_file(fs::path(task->reference_dir) / task->fragment_file)};
    out += listing(fs::path(name).filename().string(), generate_mutants(vertex, fragment, task->interface));
  }
  return out;
}

TEST(MutantsGolden, EveryTasksReferenceHasTheListedMutants) {
  const std::string now = task_listing();
  const fs::path golden = fs::path(GRADER_SOURCE_DIR) / "tests/data/mutants/tasks.txt";
  if (const char* write = std::getenv("GRADER_WRITE_MUTANTS")) {
    std::ofstream(write, std::ios::binary) << now;
    GTEST_SKIP() << "wrote " << write;
  }
  const std::string expected = read_file(golden);
  ASSERT_FALSE(expected.empty()) << golden;
  if (now == expected) return;
  // The first line that differs, and the counts.
  std::istringstream a(expected), b(now);
  std::string la, lb;
  int line = 1;
  while (std::getline(a, la) && std::getline(b, lb) && la == lb) ++line;
  ADD_FAILURE() << "mutants differ from " << golden << " at line " << line << ":\n  listed: " << la
                << "\n  now:    " << lb;
}

// Not a check: the corpus for comparing generators (see the top of this file).
TEST(MutantsGolden, CorpusForComparison) {
  const char* out_path = std::getenv("GRADER_MUTANTS_CORPUS");
  if (out_path == nullptr) GTEST_SKIP() << "GRADER_MUTANTS_CORPUS not set";
  std::ofstream out(out_path, std::ios::binary);
  const std::string data = std::string(GRADER_SOURCE_DIR) + "/tests/data/";
  const char* extra = std::getenv("GRADER_MUTANTS_EXTRA");  // more folders: EXTRA/<task>/<name>/
  for (const std::string& name : std::vector<std::string>{"ambient", "blinn", "diffuse", "emission", "flat",
                                                         "gouraud", "headlight", "phong", "point", "spot",
                                                         data + "course-world", data + "course-colour"}) {
    Result<spec::Task> task = load_task(name);
    ASSERT_TRUE(task.has_value());
    const std::string label = fs::path(name).filename().string();
    std::vector<fs::path> folders;
    for (const fs::path& root : {fs::path(GRADER_SOURCE_DIR) / "submissions" / label,
                                 fs::path(task->folder) / "mistakes", fs::path(task->folder) / "submissions",
                                 fs::path(extra ? extra : "/nonexistent") / label}) {
      if (!fs::is_directory(root)) continue;
      for (const auto& entry : fs::directory_iterator(root)) folders.push_back(entry.path());
    }
    std::sort(folders.begin(), folders.end());
    for (const fs::path& folder : folders) {
      const fs::path v = folder / task->vertex_file, f = folder / task->fragment_file;
      if (!fs::is_regular_file(v) || !fs::is_regular_file(f)) continue;
      const ShaderFile vertex{task->vertex_file, read_file(v)}, fragment{task->fragment_file, read_file(f)};
      out << listing(label + "/" + folder.filename().string(), generate_mutants(vertex, fragment, task->interface));
    }
  }
}

}  // namespace
}  // namespace grader::frontend
