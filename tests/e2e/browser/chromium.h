// What the browser tests share: where Chromium is (Debian's `chromium`, installed by
// scripts/setup-deps --for-tests), where axe-core's script is, and the rules axe-core runs.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace grader::testing {

// $CHROMIUM, else the first of Chromium's usual names on the PATH; "" when there is none.
inline std::string find_chromium() {
  if (const char* env = std::getenv("CHROMIUM")) return env;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (const char* name : {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable"}) {
    std::size_t start = 0;
    while (start <= dirs.size()) {
      const std::size_t end = std::min(dirs.find(':', start), dirs.size());
      const std::filesystem::path candidate = std::filesystem::path(dirs.substr(start, end - start)) / name;
      if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
      start = end + 1;
    }
  }
  return "";
}

inline constexpr const char* kNoChromium = "Chromium is needed for this test: scripts/setup-deps --for-tests installs it";

// axe-core's script: $AXE_CORE, else where `npm ci` in tests/e2e/browser puts it.
inline std::filesystem::path axe_core() {
  if (const char* env = std::getenv("AXE_CORE")) return env;
  return std::filesystem::path(GRADER_SOURCE_DIR) / "tests/e2e/browser/node_modules/axe-core/axe.min.js";
}

// What axe.run(context, options) is given (JavaScript): WCAG 2.1 A and AA and axe's best practices.
inline constexpr const char* kAxeRules =
    "runOnly: {type: 'tag', values: ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa', 'best-practice']}";

// A JavaScript function of axe.run's result: its violations, each with its id, impact, help and
// its first nodes with why they fail (an empty array when there are none).
inline constexpr const char* kAxeViolations =
    "(r) => r.violations.map(v => ({id: v.id, impact: v.impact, help: v.help,\n"
    "      nodes: v.nodes.slice(0, 3).map(n => n.target.join(' ') + ': ' + n.failureSummary)}))";

}  // namespace grader::testing
