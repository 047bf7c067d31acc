// Fuzz targets: the readers of what a person writes (a task file, an OBJ mesh, a pair of
// shaders), and the writers of what reaches a person (every report format, with a student's
// names and the compiler's messages in it), each taking any bytes. Whatever is wrong with the input must come back as a
// problem or a diagnostic, never as a crash, a hang or unbounded memory. scripts/fuzz runs them
// under libFuzzer (each *_fuzz.cpp is one fuzzer binary); tests/fuzz/regression_test.cpp runs them
// on every input a fuzzer ever found to crash (tests/data/fuzz/<target>/).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace grader::fuzz {

// spec::parse_task on the bytes as a task.toml.
void task_file(const std::uint8_t* data, std::size_t size);
// scene::parse_obj on the bytes as an OBJ file.
void obj(const std::uint8_t* data, std::size_t size);
// frontend::analyze on the bytes as a vertex shader, a NUL byte, then a fragment shader (no NUL:
// the bytes are the fragment shader, with the phong reference's vertex shader); and the same
// bytes as a GL driver's info log, placed in that fragment shader; and the grader's own GLSL
// reader (frontend/glsl_syntax) on the fragment shader's text.
void frontend(const std::uint8_t* data, std::size_t size);
// Every report writer (JSON, Gradescope and PrairieLearn results, HTML, the terminal summary,
// summary.csv, JUnit) on a report whose folder name, file name, compiler message and finding are
// the bytes (split at NUL bytes): each output must be valid UTF-8, the JSON valid, the terminal
// text free of control characters, the CSV free of control bytes and of cells that start like a
// formula, the JUnit text free of what XML forbids; a violation aborts (a crash to libFuzzer).
void writers(const std::uint8_t* data, std::size_t size);

struct Target {
  const char* name;  // as in tests/data/fuzz/<name>/ and the fuzzer binary fuzz_<name>
  void (*run)(const std::uint8_t* data, std::size_t size);
};
inline constexpr Target kTargets[] = {
    {"task_file", task_file}, {"obj", obj}, {"frontend", frontend}, {"writers", writers}};

}  // namespace grader::fuzz
