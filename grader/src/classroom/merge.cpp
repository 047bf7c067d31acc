#include "classroom/merge.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "report/html.h"
#include "report/json.h"
#include "report/names.h"

namespace grader::runner {
namespace {

namespace fs = std::filesystem;

// Whether a file is there; a path the filesystem refuses counts as not there.
bool file_exists(const fs::path& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

// The folders under `dir` that hold a report.json, sorted.
std::vector<std::string> students_with_reports(const std::string& dir) {
  std::vector<std::string> students;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (std::error_code entry_ec;
        entry.is_directory(entry_ec) && fs::exists(entry.path() / "report.json", entry_ec))
      students.push_back(entry.path().filename().string());
  std::sort(students.begin(), students.end());
  return students;
}

// The shard counts of the shard summaries in `dir` by index, and the students they graded.
Result<std::map<int, int>> read_shard_summaries(const std::string& dir, std::size_t& students) {
  std::map<int, int> counts;  // index -> count
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    int index = 0, used = 0;
    if (std::sscanf(name.c_str(), "summary.%d.json%n", &index, &used) != 1 ||
        static_cast<std::size_t>(used) != name.size())
      continue;
    try {
      std::ifstream in(entry.path());
      const nlohmann::json j = nlohmann::json::parse(in);
      counts[index] = j.at("shard").at("count").get<int>();
      students += j.at("students").get<std::size_t>();
    } catch (...) {
      return fail(entry.path().string() +
                  " is not a shard summary of `grader grade --shard`; remove it, or grade "
                  "that shard again");
    }
  }
  return counts;
}

}  // namespace

report::StudentRow summary_row(const std::string& student, const StudentResult& result,
                               const std::string& dir) {
  report::StudentRow row;
  row.student = student;
  row.verdict = result.verdict;
  row.score = result.score;
  row.max_score = result.max_score;
  row.wrong = result.wrong;
  row.codes = result.codes;
  row.has_html = file_exists(fs::path(dir) / student / "report.html");
  if (result.verdict != Verdict::pass && result.verdict != Verdict::fail) {
    const Diagnostic* first = nullptr;
    for (const Diagnostic& d : result.diagnostics)
      if (first == nullptr || (d.severity == Severity::error && first->severity != Severity::error)) first = &d;
    if (first != nullptr) {
      const std::string place = report::diagnostic_place(*first, first->where.file);
      row.problem = (place.empty() ? std::string() : place + ": ") + first->message;
    } else if (!result.feedback.empty()) {
      row.problem = result.feedback.front();
    }
    // The first line, and not a page of it: the student's own report has the rest.
    row.problem = row.problem.substr(0, row.problem.find('\n'));
    if (row.problem.size() > 160) {
      std::size_t cut = 157;  // not inside a UTF-8 character
      while (cut > 0 && (static_cast<unsigned char>(row.problem[cut]) & 0xC0) == 0x80) --cut;
      row.problem = row.problem.substr(0, cut) + "...";
    }
  }
  return row;
}

std::vector<report::StudentRow> summary_rows(const std::vector<StudentResult>& results,
                                             const std::string& dir) {
  std::vector<report::StudentRow> rows;
  for (const StudentResult& r : results) rows.push_back(summary_row(r.student, r, dir));
  return rows;
}

std::vector<report::JUnitCase> student_cases(const std::string& task,
                                             const std::vector<StudentResult>& results) {
  std::vector<report::JUnitCase> cases;
  for (const StudentResult& r : results) {
    report::JUnitCase c;
    c.suite = task;
    c.name = r.student;
    if (r.verdict != Verdict::pass) {
      c.failure = verdict_name(r.verdict);
      for (const FindingCode& code : r.codes) {
        c.failure += ' ';  // piece by piece: GCC 12 -O3 warns falsely (-Wrestrict) on " " + a temporary
        c.failure += report::code_name(code);
      }
      // Crashed or out of time: not judged, an error; any other verdict is the student's.
      c.error = r.verdict == Verdict::crash || r.verdict == Verdict::timeout;
      c.type = verdict_name(r.verdict);
      for (const Diagnostic& d : r.diagnostics)
        c.details += report::diagnostic_place(d, d.where.file) + ": " + d.message + "\n";
      for (const std::string& line : r.feedback) c.details += line + "\n";
    }
    c.seconds = r.seconds;
    cases.push_back(std::move(c));
  }
  return cases;
}

Result<void> write_class_summary(const std::string& dir, const std::string& suffix, const spec::Task& task,
                                 const std::vector<report::StudentRow>& rows, int shard_index,
                                 int shard_count) {
  const fs::path base = fs::path(dir) / ("summary" + suffix);
  nlohmann::json summary = report::class_summary(task.name, rows);
  if (shard_count > 1) summary["shard"] = {{"index", shard_index}, {"count", shard_count}};
  if (auto written = report::write_file_atomically(base.string() + ".json", report::dump_json(summary));
      !written)
    return written;
  if (suffix.empty())
    if (auto written = report::write_file_atomically((fs::path(dir) / "index.html").string(),
                                                     report::class_index_html(task, rows));
        !written)
      return written;
  return report::write_file_atomically(base.string() + ".csv", report::class_csv(rows));
}

Result<Shard> parse_shard(const std::string& text) {
  Shard shard;
  int used = 0;
  const bool read = std::sscanf(text.c_str(), "%d/%d%n", &shard.index, &shard.count, &used) == 2;
  if (!read || static_cast<std::size_t>(used) != text.size() || text.find_first_of(" +-") != std::string::npos ||
      shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    return fail("--shard takes K/N with 0 <= K < N, e.g. --shard 2/8 (got '" + text + "')");
  return shard;
}

Result<std::size_t> check_shards(const std::string& dir) {
  std::size_t students = 0;
  auto counts = read_shard_summaries(dir, students);
  if (!counts) return std::unexpected(counts.error());
  if (counts->empty()) return 0;
  const int count = counts->begin()->second;
  for (const auto& [index, n] : *counts)
    if (n != count)
      return fail("the shard summaries in " + dir + " disagree: summary." + std::to_string(index) +
                  ".json is one of " + std::to_string(n) + " shards, summary." +
                  std::to_string(counts->begin()->first) + ".json one of " + std::to_string(count) +
                  "; remove the summaries of the older run and grade again");
  std::string missing;
  int absent = 0;
  for (int k = 0; k < count; ++k)
    if (!counts->contains(k)) {
      if (!missing.empty()) missing += ", ";
      missing += std::to_string(k);
      missing += "/";
      missing += std::to_string(count);
      ++absent;
    }
  if (absent > 0)
    return fail((absent == 1 ? "shard " + missing + " has not finished (no summary of it in "
                             : "shards " + missing + " have not finished (no summary of them in ") +
                dir + "); run `grader grade ... --shard K/N` for each, then merge again");
  return students;
}

Result<std::size_t> merge_reports(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return fail("the results folder '" + dir + "' does not exist");
  const auto shard_students = check_shards(dir);
  if (!shard_students) return std::unexpected(shard_students.error());
  std::vector<report::StudentRow> rows;
  std::string task;
  for (const std::string& student : students_with_reports(dir)) {
    const std::string path = (fs::path(dir) / student / "report.json").string();
    Result<StudentResult> read = read_result(path);
    if (!read) return fail(path + " is not a whole report; grade that student again");
    const StudentResult& r = *read;
    if (!task.empty() && r.task != task)
      return fail(path + " is a report for task '" + r.task + "', the others are for '" + task + "'");
    task = r.task;
    rows.push_back(summary_row(student, r, dir));
  }
  if (rows.empty()) return fail("no reports under " + dir);
  if (*shard_students > rows.size()) {
    std::string problem = "the shards graded ";
    problem += std::to_string(*shard_students);
    problem += " students, but " + dir + " holds ";
    problem += std::to_string(rows.size());
    problem += " reports; grade the missing ones again";
    return fail(problem);
  }
  // The task's mistake library words the class index; without the task here, its codes do.
  spec::Task spec;
  spec.name = task;
  if (auto loaded = load_task(task)) spec = *loaded;
  if (auto written = write_class_summary(dir, "", spec, rows); !written)
    return std::unexpected(written.error());
  return rows.size();
}

}  // namespace grader::runner
