// Errors confined to a small region count, and so do errors spread thin: every shipped task's
// reference with one lighting term scaled by 0.75 or 0.95 in the line that sums the terms (a
// highlight dimmed by a quarter covers far less than 1% of most objects; a dim ambient term 5%
// off is 1/255 in every pixel, which only the bias rule sees). Each mutant is the reference with
// that one change.
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "grader/grader.h"
#include "session/session.h"
#include "support/files.h"
#include "support/temp_folder.h"

using grader::support::read_file;

namespace grader {
namespace {

namespace fs = std::filesystem;

struct Mutant {
  std::string task;
  spec::Term term;
  std::string scale;
  fs::path folder;
};

// The mutants of one task: for the reference's line that sums the lighting terms into the
// output (fragColor, or Gouraud's vColour), one mutant per term named there and per scale.
std::vector<Mutant> mutants_of(const spec::Task& task, const fs::path& root) {
  static const std::regex sum_line(R"(^\s*(fragColor|vColour)\s*=.*(ambient|diffuse|specular|emission))");
  std::vector<Mutant> out;
  for (const std::string& file : {task.vertex_file, task.fragment_file}) {
    const std::string text = read_file(fs::path(task.reference_dir) / file);
    std::istringstream lines(text);
    std::string line;
    std::size_t offset = 0;
    while (std::getline(lines, line)) {
      if (std::regex_search(line, sum_line)) {
        for (spec::Term term : spec::kLightingTerms) {
          const std::regex word("\\b" + std::string(spec::term_name(term)) + "\\b");
          if (!std::regex_search(line, word)) continue;
          for (const char* scale : {"0.75", "0.95"}) {
            const fs::path folder = root / (task.name + "-" + spec::term_name(term) + "-" + scale);
            fs::create_directories(folder);
            fs::copy(task.reference_dir, folder,
                     fs::copy_options::overwrite_existing | fs::copy_options::recursive);
            const std::string changed = std::regex_replace(
                line, word, std::string("(") + scale + " * " + spec::term_name(term) + ")");
            std::ofstream(folder / file)
                << text.substr(0, offset) << changed << text.substr(offset + line.size());
            out.push_back({task.name, term, scale, folder});
          }
        }
        return out;
      }
      offset += line.size() + 1;
    }
  }
  return out;
}

TEST(TermScaling, EveryTermScaledBy95PercentIsWrongAndNothingElse) {
  const grader::support::ScopedTestFolder root_folder;
  const fs::path& root = root_folder.path();
  std::size_t mutants_095 = 0, mutants_075 = 0;
  for (const std::string& name : list_tasks()) {
    auto task = load_task(name);
    ASSERT_TRUE(task.has_value()) << format_problem(task.error());
    const std::vector<Mutant> mutants = mutants_of(*task, root);
    if (mutants.empty()) continue;  // headlight: its colour is not a sum of named terms
    auto session = runner::Session::open(*task, CheckOptions{});
    ASSERT_TRUE(session.has_value()) << format_problem(session.error());
    for (const Mutant& m : mutants) {
      SCOPED_TRACE(m.folder.filename().string());
      const Report report = (*session)->check(Submission{m.folder.string(), "", ""});
      std::set<spec::Term> wrong;
      for (const TermReport& t : report.terms)
        if (t.status == TermStatus::wrong) wrong.insert(t.term);
      // Caught, and never blamed on another term: a quarter less by its pixels, 5% less (within
      // tolerance at most pixels of a dim term) by its bias over the whole term.
      EXPECT_EQ(report.verdict, Verdict::fail);
      EXPECT_EQ(wrong, std::set<spec::Term>{m.term});
      // verify's term-scaling mutant, the reference drawn with the term's coefficient scaled,
      // is judged as this shader is: the two are the same mutant.
      const Report scaled =
          (*session)->check_scaled(Submission{task->reference_dir, "", ""}, {m.term, std::stof(m.scale)});
      std::set<spec::Term> scaled_wrong;
      for (const TermReport& t : scaled.terms)
        if (t.status == TermStatus::wrong) scaled_wrong.insert(t.term);
      EXPECT_EQ(scaled_wrong, wrong);
      ++(m.scale == "0.75" ? mutants_075 : mutants_095);
    }
  }
  EXPECT_EQ(mutants_075, 25u);
  EXPECT_EQ(mutants_095, 25u);
}

}  // namespace
}  // namespace grader
