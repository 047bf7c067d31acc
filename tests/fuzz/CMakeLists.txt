# The fuzzer binaries, built only with -DGRADER_FUZZ=ON by scripts/fuzz, which compiles the whole
# tree with AFL++'s afl-g++-fast (coverage instrumentation) and links AFL++'s libFuzzer-style
# driver (libAFLDriver.a, from Debian's afl++ package).
find_library(AFL_DRIVER NAMES AFLDriver PATHS /usr/lib/afl /usr/local/lib/afl REQUIRED)
add_library(grader_fuzz_targets STATIC targets.cpp)
target_link_libraries(grader_fuzz_targets PUBLIC grader_lib)
foreach(target task_file obj frontend)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE grader_fuzz_targets ${AFL_DRIVER})
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endforeach()
