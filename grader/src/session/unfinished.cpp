#include "session/unfinished.h"

#include "session/isolate.h"
#include "session/task_digest.h"

namespace grader::runner {

Report untested_report(const spec::Task& task, const std::string& submission) {
  Report report;
  report.task = task.name;
  report.submission = submission;
  report.max_score = task.max_score;
  report.score_rule = task.score;
  for (const spec::JudgedTerm& judged : task.terms) {
    TermReport term;
    term.term = judged.term;
    term.status = TermStatus::untested;
    term.weight = judged.weight;
    report.terms.push_back(term);
  }
  return report;
}

Report unfinished_report(const spec::Task& task, const std::string& folder, Unfinished why, double timeout,
                         const std::string& what) {
  Report report = untested_report(task, folder);
  report.task_digest = task_digest(task);
  Finding f;
  if (why == Unfinished::timed_out) {
    report.verdict = Verdict::timeout;
    f.code = Rule::submission_timeout;
    f.message = "Grading your shaders took longer than " + seconds_text(timeout) +
                " s, so it was stopped. A loop that never ends, or runs for very long, is the usual cause.";
    f.hint = "Check the condition of every loop; lighting one point by one light needs no loop.";
  } else if (why == Unfinished::out_of_memory) {
    report.verdict = Verdict::crash;
    f.code = Rule::submission_crash;
    f.message = "Grading your shaders took more memory than the grader allows (" + what +
                "), so it was stopped. A very large array, or a shader the compiler unrolls into a huge "
                "program, is the usual cause.";
    f.hint = "Keep arrays small; lighting one point by one light needs no array.";
  } else {
    report.verdict = Verdict::crash;
    f.code = Rule::submission_crash;
    f.message = "The shader compiler or the GL driver crashed on your shaders (" + what + ").";
    f.hint = "Simplify the code you changed last; if it still crashes, show it to the teaching staff.";
  }
  report.findings.push_back(f);
  return report;
}

Report linked_folder_report(const spec::Task& task, const std::string& student) {
  Report report = untested_report(task, student);
  report.task_digest = task_digest(task);
  report.verdict = Verdict::compile_error;
  Diagnostic d;
  d.where.file = student;
  d.source = "grader";
  d.message = "the folder " + student +
              " is a link to another place; the grader does not follow links out of the class folder, so "
              "nothing was graded. Put the shader files themselves in the folder";
  report.diagnostics.push_back(d);
  return report;
}

}  // namespace grader::runner
