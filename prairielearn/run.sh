#!/usr/bin/env bash
# PrairieLearn's external-grading entrypoint (the question's info.json names it; see
# prairielearn/README.md). PrairieLearn mounts the job at /grade: the student's files in
# /grade/student, the question's tests/ folder in /grade/tests, and it reads the results from
# /grade/results/results.json. The task is /grade/tests/task.toml (a task of the course's own,
# its reference beside it), else the name in /grade/tests/TASK (a task the grader ships). A
# grader that cannot do its job still leaves a valid results.json: not gradable, with its error,
# so the student loses no attempt.
#   GRADE_ROOT   the job's folder (default /grade)
#   GRADER       the grader to run (default: grader on the PATH)
set -uo pipefail
root=${GRADE_ROOT:-/grade}
grader=${GRADER:-grader}
mkdir -p "$root/results"
results="$root/results/results.json"
errors="$root/results/grader-errors.txt"
rm -f "$results"
if [ -f "$root/tests/task.toml" ]; then
  task="$root/tests"
elif [ -f "$root/tests/TASK" ]; then
  task=$(tr -d '[:space:]' < "$root/tests/TASK")
else
  task=
  echo "the question has no tests/TASK (a task's name) and no tests/task.toml" > "$errors"
fi
if [ -n "$task" ]; then
  "$grader" check "$task" "$root/student" --prairielearn "$results" --quiet --cache "$root/cache" \
    2> "$errors"
fi
if [ ! -s "$results" ]; then
  # Only printable ASCII goes into the JSON string; backslashes and quotes are escaped.
  message=$(head -c 2000 "$errors" | LC_ALL=C tr -c '\040-\176' ' ' | sed 's/\\/\\\\/g; s/"/\\"/g')
  printf '{"gradable": false, "format_errors": ["The grader could not grade this submission: %s"], "message": "The grader could not grade this submission; please tell the teaching staff. This attempt does not count."}\n' \
    "$message" > "$results"
fi
exit 0
