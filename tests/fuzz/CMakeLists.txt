# The fuzzer binaries, built only with -DGRADER_FUZZ=ON by scripts/fuzz: the whole tree compiled
# by clang with libFuzzer's coverage instrumentation and AddressSanitizer
# (-fsanitize=fuzzer-no-link,address, set by the script), each target linked with libFuzzer.
add_library(grader_fuzz_targets STATIC targets.cpp)
target_link_libraries(grader_fuzz_targets PUBLIC grader_lib)
target_compile_definitions(grader_fuzz_targets PRIVATE GRADER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(target task_file obj frontend writers)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(fuzz_${target} PRIVATE grader_fuzz_targets)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endforeach()
