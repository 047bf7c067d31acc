#include "report/verify_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

namespace grader::report {
namespace {

std::string paint(const char* code, const std::string& text, bool colour) {
  if (!colour) return text;
  std::string painted = "\033[";
  painted += code;
  painted += "m";
  painted += text;
  painted += "\033[0m";
  return painted;
}

}  // namespace

std::string verify_mark(bool ok, bool colour) {
  return ok ? paint("32", "ok  ", colour) : paint("31;1", "BAD ", colour);
}

std::string bracketed(const std::set<std::string>& items) {
  std::string out;
  for (const std::string& item : items) {
    if (!out.empty()) out += ",";
    out += item;
  }
  return "[" + out + "]";
}

std::string bracketed(const std::set<spec::Term>& terms) {
  std::set<std::string> names;
  for (spec::Term term : terms) names.insert(spec::term_name(term));
  return bracketed(names);
}

std::string verify_line(const VerifyLine& line, bool colour) {
  char text[512];
  std::snprintf(text, sizeof text, "  %-44s %-16s %-22s %6.0f ms", line.name.c_str(),
                verdict_name(line.verdict), bracketed(line.wrong).c_str(), line.seconds * 1000);
  std::string out = verify_mark(line.ok, colour);
  out += text;
  if (!line.failure.empty()) {
    out += "  (";
    out += line.failure;
    out += ")";
  }
  out += "\n";
  return out;
}

std::string sample_failure(Verdict verdict, const std::set<spec::Term>& wrong,
                           const std::optional<std::set<std::string>>& codes,
                           const std::set<std::string>& got_codes) {
  std::string failure = "expected " + std::string(verdict_name(verdict)) + " " + bracketed(wrong);
  if (codes && *codes != got_codes) {
    failure += ", codes ";
    failure += bracketed(*codes);
    failure += ", got ";
    failure += bracketed(got_codes);
  }
  return failure;
}

std::string mistake_failure(bool detected, bool named, const std::string& code,
                            const std::set<spec::Term>& terms) {
  if (!detected) return "not detected: expected fail " + bracketed(terms);
  if (!named) return "detected, but the report does not name " + code;
  return "";
}

std::string oracle_line(const spec::SetupName& setup, const std::string& pass, double fail_fraction,
                        double worst_excess, double coverage_mismatch) {
  char line[512];
  std::snprintf(line, sizeof line,
                "  %-30s %-18s %6.3f%% beyond tolerance, worst excess %.4f, coverage %.3f%%",
                spec::setup_label(setup).c_str(), pass.c_str(), fail_fraction * 100, worst_excess,
                coverage_mismatch * 100);
  return line;
}

std::string verify_heading(const std::string& task, VerifySection section) {
  std::string heading = "task " + task + ": ";
  switch (section) {
    case VerifySection::samples:
      return heading + "samples\n";
    case VerifySection::mistakes:
      return heading + "mistake library\n";
    case VerifySection::oracle:
      return heading + "reference against the CPU oracle (double precision)\n";
  }
  return heading;
}

std::string verify_totals(std::size_t passed, std::size_t failed) {
  std::string totals = std::to_string(passed);
  totals += " passed, ";
  totals += std::to_string(failed);
  totals += " failed\n";
  return totals;
}

std::string diagnosis_line(const std::string& task, std::size_t failing, std::size_t named, std::size_t names,
                           std::size_t right, std::size_t unlabelled, std::size_t variations,
                           std::size_t variations_named) {
  const std::size_t labelled = names - unlabelled;
  char text[256];
  std::snprintf(text, sizeof text,
                "task %s: diagnosis: a library mistake named for %zu of %zu failing submissions; %zu of %zu "
                "names as labelled",
                task.c_str(), named, failing, right, labelled);
  std::string out = text;
  if (labelled > 0) {
    std::snprintf(text, sizeof text, " (precision %.0f%%)",
                  100.0 * static_cast<double>(right) / static_cast<double>(labelled));
    out += text;
  }
  if (unlabelled > 0) out += ", " + std::to_string(unlabelled) + " not labelled";
  if (variations > 0) {
    std::snprintf(text, sizeof text, "; variations of its families: %zu of %zu named (recall %.0f%%)",
                  variations_named, variations,
                  100.0 * static_cast<double>(variations_named) / static_cast<double>(variations));
    out += text;
  }
  return out + "\n";
}

std::string mistake_label(const std::string& code, const std::string& value) {
  if (value.empty()) return code;
  std::string label = code;
  label += '(';
  label += value;
  label += ')';
  return label;
}

std::string variation_miss_line(const std::string& task, const std::string& label, Verdict verdict,
                                const std::set<spec::Term>& wrong) {
  std::string line = "task " + task;
  line += ": variation ";
  line += label;
  line += ": not named (";
  line += verdict_name(verdict);
  line += ' ';
  line += bracketed(wrong);
  line += ")\n";
  return line;
}

std::string shared_colour_line(const std::string& task, const std::string& built, const std::string& from) {
  std::string line = "task " + task;
  line += ": one light colour for every term, so isolating a term zeroes only the other terms' coefficients: a "
          "term built from another term's coefficient (";
  line += built;
  line += " from the ";
  line += from;
  line += " one) shows in that term's render too and both are blamed, where a light intensity per term would "
          "blame it alone\n";
  return line;
}

std::string factor_text(float factor) {
  char number[32];
  std::snprintf(number, sizeof number, "%g", static_cast<double>(factor));
  return number;
}

std::string scaling_line(const std::string& task, const std::vector<ScalingOutcome>& outcomes) {
  if (outcomes.empty()) return "";
  std::vector<float> factors;
  std::vector<spec::Term> terms;
  for (const ScalingOutcome& o : outcomes) {
    if (std::find(factors.begin(), factors.end(), o.factor) == factors.end()) factors.push_back(o.factor);
    if (std::find(terms.begin(), terms.end(), o.term) == terms.end()) terms.push_back(o.term);
  }
  std::string out = "task " + task + ": term scaling: caught ";
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const auto caught = std::count_if(outcomes.begin(), outcomes.end(), [&](const ScalingOutcome& o) {
      return o.factor == factors[f] && o.caught;
    });
    out += (f == 0 ? "" : ", ") + std::to_string(caught) + " of " + std::to_string(terms.size()) + " at " +
           factor_text(factors[f]);
  }
  out += "; the mildest caught:";
  for (std::size_t t = 0; t < terms.size(); ++t) {
    std::optional<float> mildest;
    for (const ScalingOutcome& o : outcomes)
      if (o.term == terms[t] && o.caught && (!mildest || std::abs(1 - o.factor) < std::abs(1 - *mildest)))
        mildest = o.factor;
    out += t == 0 ? " " : ", ";
    out += spec::term_name(terms[t]);
    out += " ";
    out += mildest ? factor_text(*mildest) : "none";
  }
  return out + "\n";
}

std::string scaling_failure(spec::Term term, float factor, const std::set<spec::Term>& others_wrong) {
  std::string out = "term scaling: ";
  out += spec::term_name(term);
  out += " scaled by ";
  out += factor_text(factor);
  out += " made other terms wrong: ";
  bool first = true;
  for (spec::Term other : others_wrong) {
    out += first ? "" : ", ";
    out += spec::term_name(other);
    first = false;
  }
  return out;
}

std::string detection_matrix(const DetectionTable& table) {
  std::string out = "task " + table.task + ": scenes that detect each mistake\n";
  for (std::size_t s = 0; s < table.setups.size(); ++s) {
    out.append(2 + 46 + 2 * s, ' ');  // each setup's column a step to the right of the one before
    out += ". ";
    out += spec::setup_label(table.setups[s]);
    out += "\n";
  }
  for (const DetectionTable::Row& row : table.rows) {
    char line[128];
    std::snprintf(line, sizeof line, "  %-44s ", row.code.c_str());
    out += line;
    for (const spec::SetupName& setup : table.setups) {
      const bool here =
          std::find(row.detected_by.begin(), row.detected_by.end(), setup) != row.detected_by.end();
      out += here ? " X" : " .";
    }
    out += "\n";
  }
  for (const std::string& scene : table.redundant)
    out += "  redundant: scene " + scene + " detects no mistake that another scene does not\n";
  if (table.droppable_together.size() > 1) {
    std::string list;
    for (const std::string& scene : table.droppable_together) {
      if (!list.empty()) list += ", ";
      list += scene;
    }
    out += "  together, these scenes could go with no mistake undetected: " + list +
           " (hard cases are there for stability, not detection)\n";
  }
  return out;
}

}  // namespace grader::report
