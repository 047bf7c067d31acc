#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image: install what the
# grader needs (Debian/Ubuntu packages, scripts/setup-deps) and build it. Zip this repository
# with gradescope/setup.sh and gradescope/run_autograder at the top of the zip as Gradescope
# expects (see gradescope/README.md), and put the task's name in gradescope/TASK.
set -euo pipefail
root=${AUTOGRADER_ROOT:-/autograder}
cd "$root/source"
./scripts/build
