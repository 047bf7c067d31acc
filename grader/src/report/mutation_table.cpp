#include "report/mutation_table.h"

#include <cstdio>
#include <map>

#include "report/names.h"

namespace grader::report {

const char* fate_name(MutantFate fate) {
  switch (fate) {
    case MutantFate::killed:
      return "killed";
    case MutantFate::timed_out:
      return "timed out";
    case MutantFate::equivalent:
      return "equivalent";
    case MutantFate::below_tolerance:
      return "below tolerance";
    case MutantFate::blind_spot:
      return "blind spot";
    case MutantFate::invalid:
      return "invalid";
  }
  return "?";
}
namespace {

struct Counts {
  std::size_t mutants = 0, killed = 0, equivalent = 0, below = 0, blind_spots = 0, invalid = 0;
  void add(const MutantRow& row) {
    ++mutants;
    if (row.fate == MutantFate::killed || row.fate == MutantFate::timed_out) ++killed;  // both detected
    if (row.fate == MutantFate::equivalent) ++equivalent;
    if (row.fate == MutantFate::below_tolerance) ++below;
    if (row.fate == MutantFate::blind_spot) ++blind_spots;
    if (row.fate == MutantFate::invalid) ++invalid;
  }
  // Killed of the mutants that could be killed: valid and not equivalent.
  double score() const {
    const std::size_t killable = killed + below + blind_spots;
    return killable == 0 ? 1.0 : static_cast<double>(killed) / static_cast<double>(killable);
  }
};

std::string terms_list(const std::set<spec::Term>& terms) {
  std::string out = "[";
  for (spec::Term t : terms) {
    // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on "..." + std::string.
    if (out.size() > 1) out += ",";
    out += spec::term_name(t);
  }
  return out + "]";
}

std::string counts_line(const std::string& label, const Counts& c) {
  char text[256];
  std::snprintf(text, sizeof text, "  %-18s %7zu %6zu %10zu %10zu %10zu %7zu  %5.1f%%\n", label.c_str(),
                c.mutants, c.killed, c.equivalent, c.below, c.blind_spots, c.invalid, 100.0 * c.score());
  return text;
}

}  // namespace

std::string mutant_line(const MutantRow& row) {
  char text[64];
  std::snprintf(text, sizeof text, "%-11s %-22s ", fate_name(row.fate),
                row.fate == MutantFate::killed ? terms_list(row.wrong).c_str() : "");
  std::string out = text + row.description;
  if (row.fate == MutantFate::blind_spot) out += "  (the battery's " + spec::setup_label(row.killer) + " catches it)";
  if (row.fate == MutantFate::equivalent)
    out += "  (renders as the reference on every battery setup, at the tolerance's floor)";
  if (row.fate == MutantFate::below_tolerance) out += "  (differs on the battery, but less than the tolerance)";
  if (row.fate == MutantFate::timed_out) {
    char took[96];
    std::snprintf(took, sizeof took, "  (stopped after %.1f s: the change makes a loop endless or very long)", row.seconds);
    out += took;
  }
  if (row.fate == MutantFate::invalid) {
    out += "  (";
    out += verdict_name(row.verdict);
    out += ")";
  }
  return out + "\n";
}

std::string mutation_summary(const std::string& task, const std::vector<MutantRow>& rows,
                             const MutationFigures& figures) {
  std::map<std::string, Counts> by_operator;
  Counts all;
  for (const MutantRow& row : rows) {
    by_operator[row.op].add(row);
    all.add(row);
  }
  std::string out = "task " + task + ": mutants by operator\n";
  out += "  operator           mutants killed equivalent below tol. blind spot invalid   score\n";
  for (const auto& [op, counts] : by_operator) out += counts_line(op, counts);
  out += counts_line("all", all);
  char text[384];
  std::snprintf(
      text, sizeof text,
      "task %s: %zu mutants in %.1f s (generated %.2f s; graded on the task's scenes %.1f s, the "
      "battery %.1f s, at the floor %.1f s); survivors graded again on %zu battery setups; mutation "
      "score %.1f%% (killed, of the valid mutants that are not equivalent)\n",
      task.c_str(), all.mutants, figures.seconds, figures.generate, figures.task, figures.battery,
      figures.strict, figures.battery_setups, 100.0 * all.score());
  return out + text;
}

nlohmann::json mutation_json(const std::string& task, const std::vector<MutantRow>& rows,
                             const MutationFigures& figures) {
  std::map<std::string, Counts> by_operator;
  Counts all;
  nlohmann::json mutants = nlohmann::json::array();
  for (const MutantRow& row : rows) {
    by_operator[row.op].add(row);
    all.add(row);
    nlohmann::json m = {{"operator", row.op},
                        {"change", row.description},
                        {"fate", fate_name(row.fate)},
                        {"verdict", verdict_name(row.verdict)},
                        {"seconds", row.seconds}};
    nlohmann::json wrong = nlohmann::json::array();
    for (spec::Term t : row.wrong) wrong.push_back(spec::term_name(t));
    m["wrong"] = wrong;
    if (row.fate == MutantFate::blind_spot) m["caught_by"] = spec::setup_label(row.killer);
    mutants.push_back(std::move(m));
  }
  auto counts_json = [](const Counts& c) {
    return nlohmann::json{
        {"mutants", c.mutants},       {"killed", c.killed},           {"equivalent", c.equivalent},
        {"below_tolerance", c.below}, {"blind_spots", c.blind_spots}, {"invalid", c.invalid},
        {"score", c.score()}};
  };
  nlohmann::json operators = nlohmann::json::object();
  for (const auto& [op, counts] : by_operator) operators[op] = counts_json(counts);
  return {{"task", task},
          {"seconds", figures.seconds},
          {"rounds_seconds",
           {{"generate", figures.generate},
            {"task", figures.task},
            {"battery", figures.battery},
            {"strict", figures.strict}}},
          {"battery_setups", figures.battery_setups},
          {"all", counts_json(all)},
          {"operators", operators},
          {"mutants", mutants}};
}

}  // namespace grader::report
