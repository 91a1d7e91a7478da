// Fuzzes the Open SciVis name parser: any file name gives a layout, nothing, or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "topology/input/input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    topovol::parseOpenSciVisName(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const topovol::InputError&) {
  }
  return 0;
}
