#include "report/summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "report/json.h"
#include "report/markup.h"
#include "report/names.h"

namespace grader::report {
namespace {

// RFC 4180: quote a field that holds a comma or a quote; neutralised first (csv_text: no formula,
// no control character), and valid UTF-8 (a folder name in another encoding, too).
std::string csv_field(const std::string& raw) {
  const std::string text = csv_text(raw);
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

double rounded(double value) { return std::round(value * 100) / 100; }

}  // namespace

ClassFigures class_figures(const std::vector<StudentRow>& rows) {
  ClassFigures out;
  out.students = rows.size();
  for (const StudentRow& row : rows) ++out.verdicts[verdict_name(row.verdict)];
  std::vector<double> scores;
  for (const StudentRow& row : rows) {
    scores.push_back(row.score);
    out.max_score = std::max(out.max_score, row.max_score);
  }
  std::sort(scores.begin(), scores.end());
  if (!scores.empty()) {
    double sum = 0;
    for (double s : scores) sum += s;
    out.mean = rounded(sum / static_cast<double>(scores.size()));
    const std::size_t n = scores.size();
    out.median = rounded(n % 2 ? scores[n / 2] : (scores[n / 2 - 1] + scores[n / 2]) / 2);
    out.min = rounded(scores.front());
    out.max = rounded(scores.back());
    // Ten buckets of equal width over [0, max_score]; the last includes the top score.
    out.histogram.assign(10, 0);
    for (double s : scores) {
      const double share = out.max_score > 0 ? s / out.max_score : 0;
      ++out.histogram[std::min<std::size_t>(9, static_cast<std::size_t>(std::max(0.0, share) * 10))];
    }
  }
  // By the code's spelling, as the summary has always sorted them (then most students first).
  std::map<std::string, std::pair<FindingCode, std::size_t>> codes;
  for (const StudentRow& row : rows) {
    std::set<std::string> seen;
    for (const FindingCode& code : row.codes) {
      const std::string name = code_name(code);
      if (!seen.insert(name).second) continue;
      auto [at, added] = codes.try_emplace(name, code, 0);
      ++at->second.second;
    }
  }
  for (const auto& [name, counted] : codes) {
    // The share of the class, to 4 decimals (0.0714, not 0.07139999999999999: rounding the
    // percentage and dividing by 100 again gave a double next to the one meant).
    const double share = rows.empty() ? 0.0
                                      : std::round(1e4 * static_cast<double>(counted.second) /
                                                   static_cast<double>(rows.size())) /
                                            1e4;
    out.common.push_back({counted.first, counted.second, share});
  }
  std::stable_sort(out.common.begin(), out.common.end(),
                   [](const ClassFigures::Common& a, const ClassFigures::Common& b) { return a.students > b.students; });
  return out;
}

nlohmann::json class_summary(const std::string& task, const std::vector<StudentRow>& rows) {
  const ClassFigures figures = class_figures(rows);
  nlohmann::json out;
  out["task"] = task;
  out["students"] = figures.students;
  out["verdicts"] = figures.verdicts;
  nlohmann::json distribution;
  distribution["max_score"] = figures.max_score;
  if (figures.median) {
    distribution["mean"] = *figures.mean;
    distribution["median"] = *figures.median;
    distribution["min"] = *figures.min;
    distribution["max"] = *figures.max;
    distribution["histogram"] = figures.histogram;
  }
  out["scores"] = distribution;
  nlohmann::json common = nlohmann::json::array();
  for (const ClassFigures::Common& c : figures.common)
    common.push_back({{"code", code_name(c.code)}, {"students", c.students}, {"share", c.share}});
  out["common_findings"] = common;
  return with_valid_utf8(std::move(out));
}

// The row's terms and codes as the CSV and the class index list them.
std::string spelled_terms(const std::vector<spec::Term>& terms, const char* separator) {
  std::string out;
  // Piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on "..." + a string made in place.
  for (spec::Term term : terms) {
    if (!out.empty()) out += separator;
    out += spec::term_name(term);
  }
  return out;
}
std::string spelled_codes(const std::vector<FindingCode>& codes) {
  std::string out;
  for (const FindingCode& code : codes) {
    if (!out.empty()) out += ' ';
    out += code_name(code);
  }
  return out;
}

std::string class_csv(const std::vector<StudentRow>& rows) {
  std::ostringstream out;
  out << "student,verdict,score,max_score,wrong_terms,findings\n";
  for (const StudentRow& row : rows)
    out << csv_field(row.student) << ',' << verdict_name(row.verdict) << ',' << rounded(row.score) << ','
        << row.max_score << ',' << csv_field(spelled_terms(row.wrong, " ")) << ','
        << csv_field(spelled_codes(row.codes)) << '\n';
  return out.str();
}

}  // namespace grader::report
