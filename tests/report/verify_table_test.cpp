// Tests for report/verify_table: the lines of `grader verify` column by column, why a row is
// BAD in words, colour only when asked, and the matrix of the scenes that detect each mistake.
#include "report/verify_table.h"

#include <string>

#include <gtest/gtest.h>

namespace grader::report {
namespace {

TEST(VerifyTable, ALineHasItsColumnsAndWhyItIsBad) {
  VerifyLine line;
  line.ok = true;
  line.name = "reference";
  line.verdict = Verdict::pass;
  line.seconds = 0.0123;
  EXPECT_EQ(verify_line(line, false), "ok    " + std::string("reference") + std::string(35, ' ') + " pass" +
                                          std::string(12, ' ') + " []" + std::string(20, ' ') +
                                          "     12 ms\n");
  line.ok = false;
  line.verdict = Verdict::fail;
  line.wrong = {spec::Term::specular, spec::Term::diffuse};
  line.failure = sample_failure(Verdict::pass, {}, std::nullopt, {});
  const std::string bad = verify_line(line, false);
  EXPECT_EQ(bad.rfind("BAD   reference", 0), 0u) << bad;
  EXPECT_NE(bad.find(" [diffuse,specular] "), std::string::npos) << bad;
  EXPECT_NE(bad.find(" ms  (expected pass [])\n"), std::string::npos) << bad;
}

TEST(VerifyTable, ColourOnlyWhenAsked) {
  EXPECT_EQ(verify_mark(true, false), "ok  ");
  EXPECT_EQ(verify_mark(false, false), "BAD ");
  EXPECT_EQ(verify_mark(true, true), "\033[32mok  \033[0m");
  EXPECT_EQ(verify_mark(false, true), "\033[31;1mBAD \033[0m");
}

TEST(VerifyTable, FailuresSayWhatWasExpected) {
  EXPECT_EQ(
      sample_failure(Verdict::fail, {spec::Term::diffuse}, std::set<std::string>{"diffuse.not_clamped"}, {}),
      "expected fail [diffuse], codes [diffuse.not_clamped], got []");
  EXPECT_EQ(sample_failure(Verdict::fail, {spec::Term::diffuse}, std::set<std::string>{"a"}, {"a"}),
            "expected fail [diffuse]");
  EXPECT_EQ(mistake_failure(false, false, "diffuse.not_clamped", {spec::Term::diffuse}),
            "not detected: expected fail [diffuse]");
  EXPECT_EQ(mistake_failure(true, false, "diffuse.not_clamped", {spec::Term::diffuse}),
            "detected, but the report does not name diffuse.not_clamped");
  EXPECT_EQ(mistake_failure(true, true, "diffuse.not_clamped", {spec::Term::diffuse}), "");
  EXPECT_EQ(
      oracle_line({"sphere", "key"}, "full", 0.001, 0.5, 0),
      "  sphere/key                     full                0.100% beyond tolerance, worst excess 0.5000, "
      "coverage 0.000%");
}

TEST(VerifyTable, HeadingsAndTotals) {
  EXPECT_EQ(verify_heading("phong", VerifySection::samples), "task phong: samples\n");
  EXPECT_EQ(verify_heading("phong", VerifySection::mistakes), "task phong: mistake library\n");
  EXPECT_EQ(verify_heading("phong", VerifySection::oracle),
            "task phong: reference against the CPU oracle (double precision)\n");
  EXPECT_EQ(verify_totals(40, 2), "40 passed, 2 failed\n");
}

TEST(VerifyTable, TheDiagnosisLineGivesItsPrecisionOverTheLabelledNames) {
  EXPECT_EQ(diagnosis_line("phong", 46, 43, 45, 45, 0),
            "task phong: diagnosis: a library mistake named for 43 of 46 failing submissions; 45 of 45 names "
            "as labelled (precision 100%)\n");
  EXPECT_EQ(diagnosis_line("x", 4, 3, 3, 1, 1),
            "task x: diagnosis: a library mistake named for 3 of 4 failing submissions; 1 of 2 names as "
            "labelled (precision 50%), 1 not labelled\n");
  EXPECT_EQ(diagnosis_line("x", 2, 0, 0, 0, 0),
            "task x: diagnosis: a library mistake named for 0 of 2 failing submissions; 0 of 0 names as "
            "labelled\n");
}

TEST(VerifyTable, TheScalingLineCountsEachFactorAndNamesEachTermsMildestCatch) {
  using spec::Term;
  const std::vector<ScalingOutcome> outcomes = {
      {Term::ambient, 0.9f, false}, {Term::ambient, 0.75f, true},  {Term::diffuse, 0.9f, true},
      {Term::diffuse, 0.75f, true}, {Term::specular, 0.9f, false}, {Term::specular, 0.75f, false}};
  EXPECT_EQ(
      scaling_line("phong", outcomes),
      "task phong: term scaling: caught 1 of 3 at 0.9, 2 of 3 at 0.75; the mildest caught: ambient 0.75, "
      "diffuse 0.9, specular none\n");
  EXPECT_EQ(scaling_line("phong", {}), "");
  EXPECT_EQ(scaling_failure(Term::diffuse, 0.75f, {Term::ambient, Term::specular}),
            "term scaling: diffuse scaled by 0.75 made other terms wrong: ambient, specular");
}

TEST(VerifyTable, TheMatrixMarksTheScenesThatDetectEachMistake) {
  DetectionTable table;
  table.task = "phong";
  table.setups = {{"a", "key"}, {"b", "key"}, {"c", "key"}};
  DetectionTable::Row row;
  row.code = "diffuse.not_clamped";
  row.detected_by = {{"a", "key"}, {"c", "key"}};
  table.rows.push_back(row);
  table.redundant = {"b"};
  table.droppable_together = {"b"};
  const std::string pad(46, ' ');
  EXPECT_EQ(detection_matrix(table),
            "task phong: scenes that detect each mistake\n"
            "  " +
                pad + ". a/key\n" + "  " + pad + "  . b/key\n" + "  " + pad + "    . c/key\n" +
                "  diffuse.not_clamped" + std::string(25, ' ') + "  X . X\n" +
                "  redundant: scene b detects no mistake that another scene does not\n");
  table.droppable_together = {"b", "c"};
  EXPECT_NE(detection_matrix(table).find("  together, these scenes could go with no mistake undetected: b, c "
                                         "(hard cases are there for stability, not detection)\n"),
            std::string::npos);
}

}  // namespace
}  // namespace grader::report
