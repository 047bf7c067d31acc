// What `grader mutate` prints of each mutant and of a run, from plain rows.
#include "report/mutation_table.h"

#include <gtest/gtest.h>

namespace grader::report {
namespace {

MutantRow row(const std::string& op, MutantFate fate, double seconds = 0.2) {
  MutantRow r;
  r.op = op;
  r.description = "fragment line 9: i < 4 -> i >= 4";
  r.fate = fate;
  r.seconds = seconds;
  return r;
}

// A mutant that loops is a fate of its own, with the time it was given, and counts as detected
// (a student's shader that does the same gets `timeout`): not "killed []" in 0.0 s.
TEST(MutationTable, AMutantThatLoopsIsTimedOutWithItsTimeAndCountsAsDetected) {
  const std::string line = mutant_line(row("negate_vector", MutantFate::timed_out, 8.0));
  EXPECT_EQ(line.rfind("timed out   ", 0), 0u) << line;
  EXPECT_NE(line.find("(stopped after 8.0 s: the change makes a loop endless or very long)"), std::string::npos)
      << line;
  EXPECT_EQ(line.find("[]"), std::string::npos) << line;
  const std::string summary =
      mutation_summary("t", {row("negate_vector", MutantFate::timed_out, 8.0), row("negate_vector", MutantFate::blind_spot)}, {});
  EXPECT_NE(summary.find("mutation score 50.0%"), std::string::npos) << summary;
}

}  // namespace
}  // namespace grader::report
