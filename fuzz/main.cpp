// The libFuzzer entry point of one harness: PBGI_FUZZ_INPUT names its function of
// fuzz/inputs.h (fuzz/CMakeLists.txt builds this file once per harness).
#include "fuzz/inputs.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  pbgi::fuzz::run(pbgi::fuzz::PBGI_FUZZ_INPUT, data, size);
  return 0;
}
