// The fuzzer binary fuzz_frontend: libFuzzer's entry point (scripts/fuzz links libFuzzer).
#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  grader::fuzz::frontend(data, size);
  return 0;
}
