// The HTML reports: one page per submission (`check --out`, `grade`) and the class index of
// `grade`. Self-contained: styles and script inline, images beside the page (report/images.h
// names them), nothing fetched from a network; for `serve`, a page with its images inline too.
#pragma once

#include <string>
#include <vector>

#include "grader/grader.h"
#include "report/images.h"
#include "report/summary.h"

namespace grader::report {

// The page for one submission, to be written as report.html in the folder that holds its
// images: the verdict and score first; each wrong term with its message, hint and the mistake
// that explains it; the scene where it shows most, the reference and the submission side by
// side with a control (and hover) that swaps them, and the difference heat map; compile errors
// in the source with the line marked.
std::string submission_html(const Report& report);
// The same page as one string that needs no file beside it (`serve` shows it in a sandboxed
// frame, through srcdoc): each picture and pixels script it names that `files` holds is inline,
// a picture (and the tolerance link) as a data:image/png;base64 URI, a pixels script as the
// text of its <script> element. Byte for byte submission_html's page but for those references;
// a file `files` lacks stays named by its path.
std::string submission_html(const Report& report, const MemoryFiles& files);

// The class index, written as index.html beside the students' folders: every student linked
// to <student>/report.html, sortable by student, verdict and score, with the verdict counts
// and the most common mistakes of the class (in the words of `task`'s mistake library).
std::string class_index_html(const spec::Task& task, const std::vector<StudentRow>& rows);

}  // namespace grader::report
