// Fuzzes OpenVDB input: the bytes as a .vdb file, read as `analyze` reads it.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_input.h"
#include "topology/input/input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    topovol::loadVolumeFile(topovol::fuzz::asFile("f.vdb", data, size), {});
  } catch (const topovol::InputError&) {
  }
  return 0;
}
