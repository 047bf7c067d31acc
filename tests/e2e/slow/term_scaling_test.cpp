// Errors confined to a small region count: every shipped task's reference with one lighting term
// scaled by 0.75 or 0.9 in the line that sums the terms (a highlight dimmed by a quarter covers
// far less than 1% of most objects). Each mutant is the reference with that one change.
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
          for (const char* scale : {"0.75", "0.9"}) {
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

TEST(TermScaling, EveryTermScaledByThreeQuartersIsWrongAndNothingElse) {
  const grader::support::ScopedTestFolder root_folder;
  const fs::path& root = root_folder.path();
  std::size_t caught_09 = 0, mutants_09 = 0, mutants_075 = 0;
  std::set<std::string> missed_09;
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
      // Never blamed on another term.
      EXPECT_TRUE(wrong.empty() || wrong == std::set<spec::Term>{m.term});
      // verify's term-scaling mutant, the reference drawn with the term's coefficient scaled,
      // is judged as this shader is: the two are the same mutant.
      const Report scaled =
          (*session)->check_scaled(Submission{task->reference_dir, "", ""}, {m.term, std::stof(m.scale)});
      std::set<spec::Term> scaled_wrong;
      for (const TermReport& t : scaled.terms)
        if (t.status == TermStatus::wrong) scaled_wrong.insert(t.term);
      EXPECT_EQ(scaled_wrong, wrong);
      if (m.scale == "0.75") {
        ++mutants_075;
        EXPECT_EQ(report.verdict, Verdict::fail);
        EXPECT_EQ(wrong, std::set<spec::Term>{m.term});
      } else {
        ++mutants_09;
        if (!wrong.empty())
          ++caught_09;
        else
          missed_09.insert(m.folder.filename().string());
      }
    }
  }
  EXPECT_EQ(mutants_075, 25u);
  // A tenth less of a term is caught wherever it shows: every diffuse, specular and emission
  // term (Gouraud's highlight by its fine-sphere scene, added when `grader mutate` found it
  // missed), and the ambient term only in the ambient task (elsewhere k_a * i_a is near 0.075,
  // a tenth of which is under the 3/255 absolute tolerance).
  EXPECT_EQ(missed_09,
            (std::set<std::string>{"blinn-ambient-0.9", "diffuse-ambient-0.9", "emission-ambient-0.9",
                                   "flat-ambient-0.9", "gouraud-ambient-0.9", "phong-ambient-0.9",
                                   "point-ambient-0.9", "spot-ambient-0.9"}));
  EXPECT_EQ(caught_09 + missed_09.size(), mutants_09);
}

}  // namespace
}  // namespace grader
