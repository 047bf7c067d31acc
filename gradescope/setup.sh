#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image. Choose the base image
# Ubuntu 24.04: the build needs CMake >= 3.25, GCC >= 12 (std::expected) and glslang >= 12, which
# Ubuntu 22.04 and older do not have. Gradescope unpacks the zip that gradescope/make-zip builds
# into /autograder/source, with this file at its top: the repository is beside it.
#   setup.sh           install the packages (scripts/setup-deps, apt-get), build, warm the cache
#   setup.sh --check   only check that the zip is laid out as this script expects
set -euo pipefail
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=${AUTOGRADER_ROOT:-$(dirname "$source_dir")}
fail() {
  echo "setup.sh: $*" >&2
  exit 1
}
[ -f "$source_dir/scripts/build" ] ||
  fail "$source_dir/scripts/build is missing: the zip is not laid out as Gradescope unpacks it; build it with gradescope/make-zip"
[ -f "$source_dir/gradescope/TASK" ] || fail "$source_dir/gradescope/TASK is missing; build the zip with gradescope/make-zip"
task=$(tr -d '[:space:]' < "$source_dir/gradescope/TASK")
[ -f "$source_dir/tasks/$task/task.toml" ] ||
  fail "gradescope/TASK says '$task', which is not a task (no tasks/$task/task.toml)"
[ "${1:-}" = "--check" ] && {
  echo "setup.sh: the layout is right (task $task)"
  exit 0
}

chmod +x "$source_dir"/scripts/* "$source_dir/run_autograder" "$source_dir/gradescope/run_autograder"
[ -f "$root/run_autograder" ] && chmod +x "$root/run_autograder"
"$source_dir/scripts/setup-deps"
cmake_version=$(cmake --version | head -n 1 | grep -o '[0-9][0-9.]*' | head -n 1)
gcc_major=$(g++ -dumpversion | cut -d. -f1)
if [ "$(printf '%s\n3.25\n' "$cmake_version" | sort -V | head -n 1)" != "3.25" ] || [ "$gcc_major" -lt 12 ]; then
  fail "this image has CMake $cmake_version and GCC $gcc_major; the grader needs CMake >= 3.25 and GCC >= 12: choose the base image Ubuntu 24.04"
fi
BUILD_DIR="$source_dir/build" "$source_dir/scripts/build"
# Grade the reference once: it checks the build, and fills the render cache that run_autograder
# uses, so that each submission renders only itself.
"$source_dir/build/bin/grader" check "$task" "$source_dir/reference/$task" --quiet --cache "$root/cache" ||
  fail "the reference solution of '$task' does not pass its own task"
