// Fuzzes NRRD input: the bytes as a .nrrd file (any encoding its header names), read by teem as
// `analyze` reads it.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_volume.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  topovol::fuzz::limitMemory();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topovol::fuzz::loadAsAnalyze(topovol::fuzz::asFile("f.nrrd", data, size));
  return 0;
}
