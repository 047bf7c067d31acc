#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image (base image Ubuntu
# 22.04 or 24.04). Gradescope unpacks the zip that gradescope/make-zip builds into
# /autograder/source, with this file at its top and the portable grader in source/grader/.
#   setup.sh           install Mesa's run-time packages (apt-get), check the grader runs, warm the cache
#   setup.sh --check   only check that the zip is laid out as this script expects
set -euo pipefail
source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=${AUTOGRADER_ROOT:-$(dirname "$source_dir")}
grader="$source_dir/grader/bin/grader"
fail() {
  echo "setup.sh: $*" >&2
  exit 1
}
[ -f "$grader" ] ||
  fail "$grader is missing: the zip is not laid out as Gradescope unpacks it; build it with gradescope/make-zip"
[ -f "$source_dir/gradescope/TASK" ] || fail "$source_dir/gradescope/TASK is missing; build the zip with gradescope/make-zip"
task=$(tr -d '[:space:]' < "$source_dir/gradescope/TASK")
[ -f "$source_dir/grader/share/shader-grader/tasks/$task/task.toml" ] ||
  fail "gradescope/TASK says '$task', which is not a task of the grader (no grader/share/shader-grader/tasks/$task/task.toml)"
[ "${1:-}" = "--check" ] && {
  echo "setup.sh: the layout is right (task $task)"
  exit 0
}

chmod +x "$grader" "$source_dir/run_autograder"
[ -f "$root/run_autograder" ] && chmod +x "$root/run_autograder"
# Mesa's EGL and llvmpipe, under names Ubuntu 22.04, 24.04 and Debian all have; the grader
# needs nothing else of the machine but glibc (OSMesa is only for `--backend osmesa`, which
# run_autograder does not use, and newer Mesa has none: docs/platform.md section 2).
log=$(mktemp)
{ apt-get update -q && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  libegl1 libegl-mesa0 libgl1-mesa-dri; } > "$log" 2>&1 ||
  { tail -n 30 "$log" >&2; fail "apt-get could not install Mesa's run-time packages"; }
"$grader" --version
# Grade the reference once: it checks that the grader runs here, and fills the render cache
# that run_autograder uses, so that each submission renders only itself.
reference="$source_dir/grader/share/shader-grader/reference/$task"
if [ -d "$reference" ]; then
  "$grader" check "$task" "$reference" --quiet --cache "$root/cache" ||
    fail "the reference solution of '$task' does not pass its own task"
fi
echo "setup.sh: ready (task $task)"
