// PrairieLearn's external-grading results.json (docs.prairielearn.com, "External grading",
// "Grading results"): the score from 0 to 1, a test per judged term with points, max_points,
// message and output, and pictures as data URIs. A submission that does not compile, link or
// declare the task's interface is not gradable: "gradable": false with its errors in
// format_errors, so the student loses no attempt. The file must stay under 1 MB.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "grader/grader.h"

namespace grader::report {

inline constexpr std::size_t kPrairieLearnResultsLimit = 1000 * 1000;  // bytes of results.json

// A picture for the results: its label and the PNG file's bytes.
struct Picture {
  std::string label;
  std::string png;
};

// The pictures PrairieLearn shows beside the tests, read from the images written beside the
// report in `images_dir` (none when it is empty): for the first error that names a setup, the
// difference, the submission and the reference, of its term alone where that pass was imaged
// (Report::imaged_passes), else of the whole picture. A file that cannot be read is left out.
std::vector<Picture> prairielearn_pictures(const Report& report, const std::string& images_dir);

// The results, with as many of `pictures` (in their order) as fit under the size limit.
nlohmann::json prairielearn_results(const Report& report, const std::vector<Picture>& pictures = {});

// Whether PrairieLearn should grade it at all (false: compile, link and interface errors).
bool prairielearn_gradable(Verdict verdict);

}  // namespace grader::report
