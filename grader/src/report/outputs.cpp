#include "report/outputs.h"

#include <iostream>

#include "report/gradescope.h"
#include "report/html.h"
#include "report/json.h"
#include "report/prairielearn.h"

namespace grader::report {

Result<void> write_output(const std::string& path, const std::string& text) {
  if (path != "-") return write_file_atomically(path, text);
  std::cout << text << std::flush;
  return {};
}

Result<void> write_outputs(const Report& report, const OutputFiles& files) {
  if (!files.html.empty())
    if (auto written = write_output(files.html, submission_html(report)); !written) return written;
  if (!files.gradescope.empty())
    if (auto written = write_output(files.gradescope, dump_json(gradescope_results(report))); !written)
      return written;
  if (!files.prairielearn.empty())
    if (auto written = write_output(files.prairielearn, dump_json(prairielearn_results(
                                                            report, prairielearn_pictures(report, files.images_dir))));
        !written)
      return written;
  if (files.json.empty()) return {};
  nlohmann::json json = to_json(report);
  if (!files.inputs.is_null()) json["inputs"] = files.inputs;
  const std::string text = dump_json(json);
  for (const std::string& path : files.json)
    if (auto written = write_output(path, text); !written) return written;
  return {};
}

}  // namespace grader::report
