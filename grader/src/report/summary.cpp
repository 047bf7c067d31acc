#include "report/summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "report/json.h"
#include "report/markup.h"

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

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
  return out;
}

double rounded(double value) { return std::round(value * 100) / 100; }

}  // namespace

nlohmann::json class_summary(const std::string& task, const std::vector<StudentRow>& rows) {
  nlohmann::json out;
  out["task"] = task;
  out["students"] = rows.size();
  std::map<std::string, std::size_t> verdicts;
  for (const StudentRow& row : rows) ++verdicts[row.verdict];
  out["verdicts"] = verdicts;

  std::vector<double> scores;
  double max_score = 0;
  for (const StudentRow& row : rows) {
    scores.push_back(row.score);
    max_score = std::max(max_score, row.max_score);
  }
  std::sort(scores.begin(), scores.end());
  nlohmann::json distribution;
  distribution["max_score"] = max_score;
  if (!scores.empty()) {
    double sum = 0;
    for (double s : scores) sum += s;
    distribution["mean"] = rounded(sum / static_cast<double>(scores.size()));
    const std::size_t n = scores.size();
    distribution["median"] = rounded(n % 2 ? scores[n / 2] : (scores[n / 2 - 1] + scores[n / 2]) / 2);
    distribution["min"] = rounded(scores.front());
    distribution["max"] = rounded(scores.back());
    // Ten buckets of equal width over [0, max_score]; the last includes the top score.
    std::vector<std::size_t> buckets(10, 0);
    for (double s : scores) {
      const double share = max_score > 0 ? s / max_score : 0;
      ++buckets[std::min<std::size_t>(9, static_cast<std::size_t>(std::max(0.0, share) * 10))];
    }
    distribution["histogram"] = buckets;
  }
  out["scores"] = distribution;

  // The most common findings: a student counts once per code.
  std::map<std::string, std::size_t> codes;
  for (const StudentRow& row : rows)
    for (const std::string& code : std::set<std::string>(row.codes.begin(), row.codes.end())) ++codes[code];
  std::vector<std::pair<std::string, std::size_t>> ranked(codes.begin(), codes.end());
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  nlohmann::json common = nlohmann::json::array();
  // The share of the class, to 4 decimals (0.0714, not 0.07139999999999999: rounding the
  // percentage and dividing by 100 again gave a double next to the one meant).
  for (const auto& [code, count] : ranked)
    common.push_back({{"code", code},
                      {"students", count},
                      {"share", rows.empty() ? 0.0
                                             : std::round(1e4 * static_cast<double>(count) /
                                                          static_cast<double>(rows.size())) /
                                                   1e4}});
  out["common_findings"] = common;
  return with_valid_utf8(std::move(out));
}

std::string class_csv(const std::vector<StudentRow>& rows) {
  std::ostringstream out;
  out << "student,verdict,score,max_score,wrong_terms,findings\n";
  for (const StudentRow& row : rows)
    out << csv_field(row.student) << ',' << row.verdict << ',' << rounded(row.score) << ',' << row.max_score
        << ',' << csv_field(join(row.wrong, " ")) << ',' << csv_field(join(row.codes, " ")) << '\n';
  return out.str();
}

}  // namespace grader::report
