// The fuzzer binary fuzz_task_file: libFuzzer's entry point (scripts/fuzz links libFuzzer).
#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  grader::fuzz::task_file(data, size);
  return 0;
}
