// Image files of the renders (--out): float EXR of every pass and PNG of what a viewer sees.
// OpenImageIO lives in a module loaded only here (it costs ~0.4 s of start-up per process).
#pragma once

#include <expected>
#include <string>
#include <vector>

#include "judge/judge.h"

namespace grader::report {

// Per setup a folder "<scene>-<light>", per pass "<pass>_reference", "<pass>_submission" (EXR,
// and PNG for the full picture) and "<pass>_tolerance.exr": the per-pixel tolerance the
// comparison used (one value, in all three channels).
std::expected<void, std::string> write_renders(const std::string& dir, const spec::Task& task,
                                               const std::vector<judge::SetupRenders>& renders);

// One image: RGB float data, 3 channels per pixel, rows from the top. ".png" clamps to [0,1]
// and writes 8 bits; ".exr" keeps floats, NaN and Inf included.
std::expected<void, std::string> write_image(const std::string& path, int width, int height,
                                             const std::vector<float>& rgb);

}  // namespace grader::report
