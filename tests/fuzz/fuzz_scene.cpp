// Fuzzes the scene parser: the bytes as a scene file (its volume, if any, is not read).
#include <cstddef>
#include <cstdint>

#include "render/scene/scene.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    topovol::loadScene(topovol::fuzz::asFile("f.json", data, size), {});
  } catch (const topovol::InputError&) {
  }
  return 0;
}
