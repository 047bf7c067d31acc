#include "console/grade.h"

#include <chrono>
#include <cstdio>

#include "report/markup.h"

namespace grader::console {

std::function<void(const runner::GradeProgress&)> progress_printer(bool tty, std::ostream& err) {
  using Event = runner::GradeProgress::Event;
  const auto start = std::chrono::steady_clock::now();
  return [tty, start, &err, resumed = std::size_t{0}](const runner::GradeProgress& p) mutable {
    if (p.event == Event::resumed) {
      resumed = p.done;
      err << "resuming: " << p.done << " of " << p.total << " already graded";
      if (p.stale > 0) err << "; " << p.stale << " graded again (their files or the task changed since)";
      err << "\n";
      return;
    }
    if (p.event == Event::stopping) {
      err << (tty ? "\n" : "") << "stopping after the " << p.in_flight << " submission"
          << (p.in_flight == 1 ? "" : "s") << " in flight; Ctrl-C again to stop now\n"
          << std::flush;
      return;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = elapsed > 0 ? static_cast<double>(p.done - resumed) / elapsed : 0;
    const double left = rate > 0 ? static_cast<double>(p.total - p.done) / rate : 0;
    char line[512];
    // The folder's name as a student chose it, with its control characters made visible.
    const std::string student = report::terminal_text(p.last->student);
    std::snprintf(line, sizeof line, "[%zu/%zu] %.1f/s, %.0f s left  %s: %s (%.1f)", p.done, p.total, rate, left,
                  student.c_str(), verdict_name(p.last->verdict), p.last->score);
    if (tty)
      err << "\r\033[K" << line << std::flush;
    else
      err << line << "\n";
  };
}

void print_grade_totals(const std::vector<report::StudentRow>& rows, const std::string& suffix,
                        const std::string& out_dir, std::ostream& out) {
  out << rows.size() << " submissions:";
  for (const auto& [verdict, count] : report::class_figures(rows).verdicts) out << " " << count << " " << verdict;
  out << "\nreports and summary" << suffix << ".json, summary" << suffix << ".csv"
      << (suffix.empty() ? ", index.html" : "") << " in " << out_dir << "\n";
}

}  // namespace grader::console
