#include "console/verify.h"

#include <algorithm>
#include <set>
#include <utility>

#include "checks/samples.h"
#include "report/mutation_table.h"
#include "report/verify_table.h"
#include "spec/task.h"

namespace grader::console {
namespace {

// A library mistake's row as verify prints it: its code, and its parameter's value in a family.
std::string label(const runner::MistakeRow& row) {
  return report::mistake_label(row.mistake.code, row.value);
}

// A mutant's outcome as the report writers take it.
report::MutantRow mutant_row(const runner::MutantOutcome& o) {
  return {frontend::operator_name(o.mutant.op), o.mutant.description(), o.fate, o.verdict, o.wrong, o.killer,
          o.seconds};
}

// Prints the rows of `verify` as they come, and keeps count of them and their JUnit cases.
class VerifyPrinter {
 public:
  VerifyPrinter(std::ostream& out, bool colour) : out_(out), colour_(colour) {}

  // The callbacks of verify_task for `name`, its headings not yet printed.
  runner::VerifyCallbacks callbacks_for(const std::string& name) {
    task_ = name;
    mistakes_heading_ = oracle_heading_ = false;
    scaling_.clear();
    runner::VerifyCallbacks callbacks;
    callbacks.on_row = [this](const runner::VerifyRow& row) { sample(row); };
    callbacks.on_mistake = [this](const runner::MistakeRow& row) { mistake(row); };
    callbacks.on_scaling = [this](const runner::ScalingRow& row) { scaled(row); };
    callbacks.on_oracle = [this](const runner::OracleRow& row) { oracle(row); };
    return callbacks;
  }
  // A row of any kind, counted and kept as a JUnit case; `failure` is empty when it is ok.
  void count(bool ok, const std::string& name, const std::string& failure, double seconds) {
    ++totals_.total;
    if (!ok) ++totals_.failed;
    report::JUnitCase c;
    c.suite = task_;
    c.name = name;
    c.failure = failure;
    c.seconds = seconds;
    totals_.junit.push_back(std::move(c));
  }
  const std::vector<report::ScalingOutcome>& scaling() const { return scaling_; }
  VerifyTotals& totals() { return totals_; }

 private:
  void sample(const runner::VerifyRow& row) {
    report::VerifyLine line;
    line.ok = row.outcome.matches;
    line.name = row.sample.name;
    line.verdict = row.outcome.got_verdict;
    line.wrong = row.outcome.got_wrong;
    line.seconds = row.seconds;
    if (!line.ok)
      line.failure =
          report::sample_failure(row.sample.verdict, row.sample.wrong, row.sample.codes, row.outcome.got_codes);
    out_ << report::verify_line(line, colour_) << std::flush;
    count(line.ok, "sample " + row.sample.name, line.failure, row.seconds);
  }
  void mistake(const runner::MistakeRow& row) {
    if (!mistakes_heading_) out_ << report::verify_heading(task_, report::VerifySection::mistakes);
    mistakes_heading_ = true;
    const std::set<spec::Term> expected(row.mistake.terms.begin(), row.mistake.terms.end());
    report::VerifyLine line;
    line.ok = row.ok();
    line.name = label(row);
    line.verdict = row.got_verdict;
    line.wrong = row.got_wrong;
    line.seconds = row.seconds;
    line.failure = report::mistake_failure(row.detected, row.named, row.mistake.code, expected);
    out_ << report::verify_line(line, colour_) << std::flush;
    count(line.ok, "mistake " + line.name, line.failure, row.seconds);
  }
  void oracle(const runner::OracleRow& row) {
    if (!oracle_heading_) out_ << report::verify_heading(task_, report::VerifySection::oracle);
    oracle_heading_ = true;
    const std::string line =
        report::oracle_line(row.setup, row.pass, row.fail_fraction, row.worst_excess, row.coverage_mismatch);
    out_ << report::verify_mark(row.ok, colour_) << line << "\n";
    if (!row.ok && !row.coverage_advice.empty()) out_ << "      " << row.coverage_advice << "\n";
    count(row.ok, "oracle " + spec::setup_label(row.setup) + " " + row.pass,
          row.ok ? "" : line + (row.coverage_advice.empty() ? "" : ": " + row.coverage_advice), 0);
  }
  void scaled(const runner::ScalingRow& row) {
    scaling_.push_back({row.term, row.factor, row.caught});
    std::string failure;
    if (!row.ok()) {
      failure = report::scaling_failure(row.term, row.factor, row.others_wrong);
      out_ << report::verify_mark(false, colour_) << failure << "\n";
    }
    count(row.ok(), std::string("scaling ") + spec::term_name(row.term) + " " + report::factor_text(row.factor),
          failure, 0);
  }

  std::ostream& out_;
  bool colour_;
  VerifyTotals totals_;
  std::string task_;  // the one being verified
  bool mistakes_heading_ = false, oracle_heading_ = false;
  std::vector<report::ScalingOutcome> scaling_;  // the task's, printed after its mistakes
};

// Which scene detects which mistake of `task`, as verify_task found.
report::DetectionTable detection_table(const std::string& task, const runner::TaskVerification& verified) {
  report::DetectionTable table;
  table.task = task;
  table.setups = verified.setups;
  for (const runner::MistakeRow& row : verified.mistakes) {
    report::DetectionTable::Row line;
    line.code = label(row);
    line.detected_by = row.detected_by;
    table.rows.push_back(std::move(line));
  }
  table.redundant = verified.redundant;
  table.droppable_together = verified.droppable_together;
  return table;
}

// A task's figures, after its rows: the detection matrix, the diagnosis, the scaling mutants,
// the oracle's hints.
void print_figures(const spec::Task& task, const runner::TaskVerification& verified,
                   const std::vector<report::ScalingOutcome>& scaling, std::ostream& out) {
  if (!verified.mistakes.empty()) out << report::detection_matrix(detection_table(task.name, verified));
  const runner::DiagnosisFigures& d = verified.diagnosis;
  const auto varied_named = std::count_if(verified.variations.begin(), verified.variations.end(),
                                          [](const runner::VariationRow& v) { return v.named; });
  out << report::diagnosis_line(task.name, d.failing, d.named, d.names, d.right, d.unlabelled,
                                verified.variations.size(), static_cast<std::size_t>(varied_named));
  for (const runner::VariationRow& v : verified.variations)
    if (!v.named)
      out << report::variation_miss_line(
          task.name, report::mistake_label(v.mistake.code, v.value), v.got_verdict,
          v.got_wrong);
  out << report::scaling_line(task.name, scaling);
  for (const std::string& hint : verified.oracle_hints)
    out << "task " << task.name << ": the reference disagrees with the oracle; " << hint << "\n";
  if (task.interface.shared_light_colour()) {
    std::vector<spec::Term> terms;
    for (spec::Term term : spec::kLightingTerms)
      if (task.judged(term)) terms.push_back(term);
    if (terms.size() >= 2)
      out << report::shared_colour_line(task.name, spec::term_name(terms[1]), spec::term_name(terms[0]));
  }
  for (const std::string& warning : verified.warnings) out << "task " << task.name << ": warning: " << warning << "\n";
}

}  // namespace

Result<VerifyTotals> verify(const VerifyRequest& request, std::ostream& out) {
  const std::vector<std::string> tasks = request.tasks.empty() ? list_tasks() : request.tasks;
  if (tasks.empty()) return fail("no tasks found");
  auto samples = runner::find_samples(request.samples_root);
  if (!samples) return std::unexpected(samples.error());
  VerifyPrinter printer(out, request.colour);
  for (const std::string& name : tasks) {
    auto task = load_task(name);
    if (!task) return std::unexpected(task.error());
    out << report::verify_heading(task->name, report::VerifySection::samples);
    auto verified =
        runner::verify_task(*task, *samples, request.options, printer.callbacks_for(task->name), request.scenes);
    if (!verified) return std::unexpected(verified.error());
    print_figures(*task, *verified, printer.scaling(), out);
    if (!request.mutants) continue;
    // The mutants' figures; a blind spot is a failed check.
    std::vector<report::MutantRow> rows;
    runner::MutateOptions mutate_options;
    mutate_options.check = request.options;
    auto run = runner::mutate_task(*task, mutate_options, [&](const runner::MutantOutcome& o) {
      rows.push_back(mutant_row(o));
      const bool blind_spot = o.fate == report::MutantFate::blind_spot;
      const std::string line = blind_spot ? report::mutant_line(rows.back()) : "";
      if (blind_spot) out << "BAD   " << line;
      printer.count(!blind_spot, "mutant " + o.mutant.description(), line, o.seconds);
    });
    if (!run) return std::unexpected(run.error());
    out << report::mutation_summary(task->name, rows, run->figures);
  }
  out << report::verify_totals(printer.totals().total - printer.totals().failed, printer.totals().failed);
  return std::move(printer.totals());
}

Result<MutateTotals> mutate(const MutateRequest& request, std::ostream& out) {
  const std::vector<std::string> tasks = request.tasks.empty() ? list_tasks() : request.tasks;
  if (tasks.empty()) return fail("no tasks found");
  MutateTotals totals;
  for (const std::string& name : tasks) {
    auto task = load_task(name);
    if (!task) return std::unexpected(task.error());
    out << "task " << task->name << ": mutants of the reference\n";
    std::vector<report::MutantRow> rows;
    auto run = runner::mutate_task(*task, request.options, [&](const runner::MutantOutcome& o) {
      rows.push_back(mutant_row(o));
      out << report::mutant_line(rows.back()) << std::flush;
    });
    if (!run) return std::unexpected(run.error());
    out << report::mutation_summary(task->name, rows, run->figures);
    totals.tasks.push_back(report::mutation_json(task->name, rows, run->figures));
    for (const report::MutantRow& row : rows)
      totals.blind_spots = totals.blind_spots || row.fate == report::MutantFate::blind_spot;
    if (request.library_dir.empty()) continue;
    const std::string dir = tasks.size() == 1 ? request.library_dir : request.library_dir + "/" + task->name;
    auto drafts = runner::write_library_drafts(*task, *run, dir);
    if (!drafts) return std::unexpected(drafts.error());
    out << "task " << task->name << ": " << drafts->size()
        << " draft library mistakes (killed mutants no library mistake explains) written to " << dir << "\n";
  }
  return totals;
}

}  // namespace grader::console
