// Fuzzes the window's script reader: the bytes as a --script file.
#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_input.h"
#include "topology/base/base.h"
#include "ui/script.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    topovol::readScript(topovol::fuzz::asFile("f.txt", data, size));
  } catch (const topovol::InputError&) {
  }
  return 0;
}
