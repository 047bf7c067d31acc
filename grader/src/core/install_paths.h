// Where the grader's own files are. An installed grader (`cmake --install`, the .deb) finds
// them relative to its executable, under the GNUInstallDirs paths it was configured with: the
// tasks, references and sample submissions in <prefix>/share/shader-grader, the images module
// in <libdir>/shader-grader. A grader run from its build folder has no such tree beside it and
// uses the source tree it was built from.
#pragma once

#include <filesystem>

namespace grader {

// The running executable (/proc/self/exe), and its folder; empty if it cannot be read.
std::filesystem::path executable_path();
std::filesystem::path executable_dir();

// The folder that holds tasks/, reference/ and submissions/: the installed one beside the
// executable when it exists, else the source tree.
std::filesystem::path data_dir();

// Where an installed grader keeps its images module (it may not exist: a build folder keeps
// the module beside the executable).
std::filesystem::path installed_module_dir();

}  // namespace grader
