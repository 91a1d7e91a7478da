// An image as the renderer produces it: linear RGB floats, rows from the top.
#pragma once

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

}  // namespace topovol
