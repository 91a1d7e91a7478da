// Images: allocation, accumulation of passes, and conversion to 8-bit sRGB.
#include "render/image.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "render/scene/scene.h"

namespace topovol {

namespace {

constexpr int kTable = 65536;

const std::array<uint8_t, kTable>& srgbTable() {
  static const std::array<uint8_t, kTable> table = [] {
    std::array<uint8_t, kTable> t{};
    for (int i = 0; i < kTable; ++i) t[i] = uint8_t(std::lround(linearToSrgb(float(i) / (kTable - 1)) * 255));
    return t;
  }();
  return table;
}

}  // namespace

std::vector<uint8_t> toSrgb8(const Image& image) {
  const auto& table = srgbTable();
  std::vector<uint8_t> out(image.rgb.size());
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = table[size_t(std::lround(std::clamp(image.rgb[i], 0.0f, 1.0f) * (kTable - 1)))];
  return out;
}

}  // namespace topovol
