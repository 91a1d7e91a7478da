// Fuzzes the raw reader: the first four bytes choose the name's dimensions (1 to 16 each) and
// value type, the rest is the file.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "tests/fuzz/fuzz_input.h"
#include "topology/input/input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 4) return 0;
  static const char* kTypes[] = {"uint8", "int8", "uint16", "int16", "uint32", "int32", "float32", "float64"};
  const std::string name = "f_" + std::to_string(data[0] % 16 + 1) + "x" + std::to_string(data[1] % 16 + 1) + "x" +
                           std::to_string(data[2] % 16 + 1) + "_" + kTypes[data[3] % 8] + ".raw";
  const std::string path = topovol::fuzz::asFile(name, data + 4, size - 4);
  try {
    topovol::readRawVolume(path, std::nullopt);
  } catch (const topovol::InputError&) {
  }
  std::filesystem::remove(path);  // names vary (4,096 dimensions by 8 types): leave none behind
  return 0;
}
