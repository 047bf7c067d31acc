// The fuzzer binary fuzz_writers: libFuzzer's entry point (scripts/fuzz links libFuzzer).
#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  grader::fuzz::writers(data, size);
  return 0;
}
