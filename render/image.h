// An image as the renderer produces it: linear RGB floats composited over the background, and the
// opacity each pixel's rays gathered (0 where only the background shows); rows from the top.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace topovol {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;    // 3 per pixel
  std::vector<float> alpha;  // 1 per pixel

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(size_t(w) * h * 3, 0.0f), alpha(size_t(w) * h, 0.0f) {}
  float* pixel(int x, int y) { return rgb.data() + (size_t(y) * width + x) * 3; }
  const float* pixel(int x, int y) const { return rgb.data() + (size_t(y) * width + x) * 3; }
  std::size_t bytes() const { return (rgb.size() + alpha.size()) * sizeof(float); }
  // Sets pixel (x, y) from a colour and its opacity.
  void set(int x, int y, const std::array<float, 4>& rgba) {
    std::copy(rgba.begin(), rgba.begin() + 3, pixel(x, y));
    alpha[size_t(y) * width + x] = rgba[3];
  }
};

// The image as 8-bit sRGB (clamped to [0, 1]), through a 65536-entry table: within 0.03 of a level
// of the exact curve, and fast enough for a window's every frame.
std::vector<uint8_t> toSrgb8(const Image& image);

// The most pixels readLinearImage reads: 16384 x 8192, an environment map's largest usual size.
constexpr int64_t kMostImagePixels = int64_t{1} << 27;

// Reads an EXR file's first three channels (one channel: grey in all three) as linear RGB, opaque, as
// writeImage writes them and Blender renders them. Refused before any pixel is read: anything but
// a regular file, more than kMostImagePixels pixels, more than the memory available. Throws
// InputError naming the file.
Image readLinearImage(const std::string& path);

}  // namespace topovol
