// Fuzzes NIfTI input: the bytes as a .nii file, or a .nii.gz one when they start as gzip does,
// read by nifti2_io as `analyze` reads it.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_volume.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  topovol::fuzz::limitMemory();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  topovol::fuzz::loadAsAnalyze(topovol::fuzz::asFile(gzip ? "f.nii.gz" : "f.nii", data, size));
  return 0;
}
