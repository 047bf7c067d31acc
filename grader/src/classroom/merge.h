// The class summary of `grade` (summary.json, summary.csv, index.html), and `merge`, which
// builds it from the reports of every shard.
#pragma once

#include <cstddef>
#include <expected>
#include <string>
#include <vector>

#include "classroom/bulk.h"
#include "report/junit.h"
#include "report/summary.h"

namespace grader::runner {

// The summary's row of `student`, whose report is `result`; it links <dir>/<student>/report.html
// when there is one.
report::StudentRow summary_row(const std::string& student, const StudentResult& result,
                               const std::string& dir);
// One row per result of `grade_class`, its pictures and reports under `dir`.
std::vector<report::StudentRow> summary_rows(const std::vector<StudentResult>& results,
                                             const std::string& dir);
// One JUnit case per student of `task`; one that did not pass fails with its verdict and codes.
std::vector<report::JUnitCase> student_cases(const std::string& task,
                                             const std::vector<StudentResult>& results);

// summary<suffix>.json and .csv in `dir`; index.html too for the whole class (no suffix). A
// shard's summary says which shard it is, so that `merge` can tell when one is missing.
Result<void> write_class_summary(const std::string& dir, const std::string& suffix, const spec::Task& task,
                                 const std::vector<report::StudentRow>& rows, int shard_index = 0,
                                 int shard_count = 1);

// "K/N" with 0 <= K < N, and nothing else; the error says what --shard takes.
struct Shard {
  int index = 0, count = 1;
};
Result<Shard> parse_shard(const std::string& text);

// The summaries the shards of a `grade --shard K/N` run wrote into `dir`: an error when one of
// them is missing, or they disagree on N, so that `merge` never builds a class summary of part
// of a class. Else the number of students the shards graded together (0: no shard summaries,
// the run was not sharded).
Result<std::size_t> check_shards(const std::string& dir);

// `grader merge`: the class summary from every report under `dir` (after shards have run, on
// any machine). Returns the number of reports, or what is wrong.
Result<std::size_t> merge_reports(const std::string& dir);

}  // namespace grader::runner
