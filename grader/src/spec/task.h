// Reading a task: tasks/<name>/task.toml and its mistake library into the plain data of
// grader/task.h, every problem with its file, line and column.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "grader/problem.h"
#include "grader/task.h"

namespace grader::spec {

// Whether grading `task` at `resolution` pixels fits within `memory_bytes` of address space
// (0: no limit): nothing when it fits, else a problem in no file that says what it needs, with
// the largest resolution that fits. The task reader asks it for the task's own resolution and
// the default limit; the command line for a --resolution or --memory-mb a person gives.
Result<void> check_memory(const Task& task, int resolution, std::size_t memory_bytes);

// When grading the task at its own resolution does not fit within `memory_bytes` and the scenes
// with a resolution of their own are why: the largest size (a multiple of 16) every one of them
// may have for it to fit, and the scenes above it, largest first; nothing when no such cap helps.
// The task reader words its advice about those scenes with it.
struct OwnSizeCap {
  int cap = 0;
  std::vector<std::size_t> scenes;  // indices into task.scenes of those drawn larger than `cap`
};
std::optional<OwnSizeCap> own_size_cap(const Task& task, std::size_t memory_bytes);

// The size in pixels (square) a scene is drawn at when the task is graded at `resolution`: the
// scene's own resolution scaled by resolution / task.resolution (rounded, at least 16), or
// `resolution` itself for a scene without one.
int scene_resolution(const Task& task, const Scene& scene, int resolution);

// The text of a TOML file a person wrote (a mistake.toml, an expect.toml): read as
// read_input_file reads (a regular file, at most 1 MiB), and refused when it is nested deeper
// than the TOML reader can follow (a dotted key of thousands of parts overflows its stack).
// `what` names it in messages.
Result<std::string> read_toml_file(const std::string& path, const std::string& what);

// A role the declared model needs for the task's judged terms and light setups, for one light
// slot, and why (in words for an error message).
struct NeededRole {
  Role role;
  int light = 0;
  std::string why;
};
std::vector<NeededRole> needed_roles(const Task& task);

// Reads and validates a task file and its mistake library (mistakes/ beside it). Every problem
// names the file, line and column.
Result<Task> load_task(const std::string& spec_path);
// The task file alone, from text; `spec_path` is used for messages and to resolve relative
// paths. The mistake library is not read.
Result<Task> parse_task(const std::string& text, const std::string& spec_path);
// The task with only the named scenes: each name is a scene ("tiny-far", every light setup of
// it) or one setup ("sphere/behind"); a name the task does not have is a problem.
Result<Task> only_scenes(const Task& task, const std::vector<std::string>& names);

}  // namespace grader::spec
