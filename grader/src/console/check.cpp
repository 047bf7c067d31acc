#include "console/check.h"

#include <filesystem>

#include "report/outputs.h"
#include "report/text.h"

namespace grader::console {

Result<void> deliver(const Report& report, const CheckOutputs& o, std::ostream& out) {
  namespace fs = std::filesystem;
  report::OutputFiles files;
  if (!o.json.empty()) files.json.push_back(o.json);
  const std::string html_path = o.out_dir.empty() ? "" : (fs::path(o.out_dir) / "report.html").string();
  if (!o.out_dir.empty()) {
    files.json.push_back((fs::path(o.out_dir) / "report.json").string());
    files.html = html_path;
  }
  files.gradescope = o.gradescope;
  files.prairielearn = o.prairielearn;
  files.images_dir = o.images_dir;
  if (auto written = report::write_outputs(report, files); !written) return written;
  if (!o.quiet && o.json != "-" && o.gradescope != "-" && o.prairielearn != "-") {
    out << report::summary(report, o.colour, o.paths);
    if (!html_path.empty())
      out << "report with pictures: " << html_path << "\n";
    else if (report.verdict == Verdict::fail)
      out << "to see where it differs: add --out DIR, then open DIR/report.html\n";
  }
  out << std::flush;
  return {};
}

}  // namespace grader::console
