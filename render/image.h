// An image as the renderer produces it: linear RGB floats, rows from the top.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace topovol {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // 3 per pixel

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(size_t(w) * h * 3, 0.0f) {}
  float* pixel(int x, int y) { return rgb.data() + (size_t(y) * width + x) * 3; }
  const float* pixel(int x, int y) const { return rgb.data() + (size_t(y) * width + x) * 3; }
};

// The image as 8-bit sRGB (clamped to [0, 1]), through a 65536-entry table: within 0.03 of a level
// of the exact curve, and fast enough for a window's every frame.
std::vector<uint8_t> toSrgb8(const Image& image);

}  // namespace topovol
