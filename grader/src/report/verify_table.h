// The text of `grader verify`: a line per sample, library mistake and oracle check, and the
// matrix of the scenes that detect each mistake. It formats; the caller prints.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "grader/grader.h"

namespace grader::report {

// "ok  " in green, or "BAD " in bold red; plain without colour.
std::string verify_mark(bool ok, bool colour);

// A set as "[a,b]".
std::string bracketed(const std::set<std::string>& items);
std::string bracketed(const std::set<spec::Term>& terms);

// One sample or library mistake as checked.
struct VerifyLine {
  bool ok = false;
  std::string name;                 // the sample's name, or the mistake's code
  Verdict verdict = Verdict::pass;  // got
  std::set<spec::Term> wrong;       // got
  double seconds = 0;
  std::string failure;  // why it is not as expected (sample_failure, mistake_failure)
};
// Its line, mark first, "\n" last.
std::string verify_line(const VerifyLine& line, bool colour);

// Why a sample did not get its label: "expected fail [diffuse]", and the codes when the label
// gives them and they differ.
std::string sample_failure(Verdict verdict, const std::set<spec::Term>& wrong,
                           const std::optional<std::set<std::string>>& codes,
                           const std::set<std::string>& got_codes);
// Why a library mistake is not right: not detected (`terms`: the ones it makes wrong), or not
// named `code` in the report; empty when it is both.
std::string mistake_failure(bool detected, bool named, const std::string& code,
                            const std::set<spec::Term>& terms);

// One check of the reference against the CPU oracle, without mark or "\n" (it is the JUnit
// failure as well).
std::string oracle_line(const spec::SetupName& setup, const std::string& pass, double fail_fraction,
                        double worst_excess, double coverage_mismatch);

enum class VerifySection { samples, mistakes, oracle };
// "task <task>: samples" and the others, "\n" last.
std::string verify_heading(const std::string& task, VerifySection section);
// "<passed> passed, <failed> failed\n"
std::string verify_totals(std::size_t passed, std::size_t failed);

// "task <task>: diagnosis: a library mistake named for <named> of <failing> failing submissions;
// <right> of <labelled names> names as labelled (precision <p>%)[, <unlabelled> not labelled]\n"
// With variations (students' variations of the library's families, runner::VariationRow), it adds
// "; variations of its families: <named> of <variations> named (recall <r>%)".
std::string diagnosis_line(const std::string& task, std::size_t failing, std::size_t named, std::size_t names,
                           std::size_t right, std::size_t unlabelled, std::size_t variations = 0,
                           std::size_t variations_named = 0);
// "<code>(<value>)": a library mistake of a family at one value of its parameter; the code alone
// without one.
std::string mistake_label(const std::string& code, const std::string& value);
// "task <task>: variation <label>: not named (<verdict> [<terms>])\n": a variation missed.
std::string variation_miss_line(const std::string& task, const std::string& label, Verdict verdict,
                                const std::set<spec::Term>& wrong);

// For a task with one light colour for every term: what its renders can no longer tell apart.
// `built`, `from`: two of the task's judged terms, for the example ("diffuse", "ambient").
std::string shared_colour_line(const std::string& task, const std::string& built = "diffuse",
                               const std::string& from = "ambient");

// A scale factor as the lines print it: "0.9".
std::string factor_text(float factor);

// A term-scaling mutant's outcome: the reference with `term` scaled by `factor`.
struct ScalingOutcome {
  spec::Term term = spec::Term::diffuse;
  float factor = 1.0f;
  bool caught = false;
};
// "task <task>: term scaling: caught <n> of <terms> at 0.95, ...; the mildest caught: ambient
// 0.75, diffuse 0.95, ...\n" (a term caught at no factor: "none"); empty without outcomes.
std::string scaling_line(const std::string& task, const std::vector<ScalingOutcome>& outcomes);
// A scaled term blamed on other terms, without mark or "\n" (it is the JUnit failure as well).
std::string scaling_failure(spec::Term term, float factor, const std::set<spec::Term>& others_wrong);

// Which scene detects which mistake, and the scenes that add nothing.
struct DetectionTable {
  std::string task;
  std::vector<spec::SetupName> setups;  // the columns
  struct Row {
    std::string code;
    std::vector<spec::SetupName> detected_by;
  };
  std::vector<Row> rows;
  std::vector<std::string> redundant;           // scenes that detect no mistake no other does
  std::vector<std::string> droppable_together;  // ones that could all go at once
};
// Its heading, a row per mistake under a column per setup, and the notes on redundant scenes.
std::string detection_matrix(const DetectionTable& table);

}  // namespace grader::report
