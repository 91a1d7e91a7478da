// The ray of a pixel in a pass: its jittered sub-pixel position and sample offset come from a hash
// of (pixel, pass), so that after k passes an image depends on the scene and k alone.
#pragma once

#include <cstdint>

#include "render/scene/scene.h"
#include "topology/base/base.h"

namespace topovol {

struct PixelRay {
  Vec3 direction;      // unit, world
  double offset = 0;   // samples at (k + offset) * step along the ray
};

// The jitter of pixel `pixel` in pass `pass` (from 1) along dimension `dim` (0, 1: sub-pixel; 2:
// sample offset), in [0, 1).
inline double passJitter(uint64_t pixel, int pass, int dim) {
  return unitInterval(mixBits((uint64_t(pass) << 40) ^ (pixel << 2) ^ uint64_t(dim)));
}

// Pixel (x, y)'s number in a `width`-wide image, for the hashes of its random numbers.
inline uint64_t pixelIndex(int width, int x, int y) { return uint64_t(y) * uint64_t(width) + uint64_t(x); }

// The ray through pixel (x, y) of a `width`-wide image in pass `pass`.
inline PixelRay pixelRay(const PinholeCamera& camera, int width, int x, int y, int pass) {
  const uint64_t pixel = pixelIndex(width, x, y);
  return {camera.direction(x + passJitter(pixel, pass, 0), y + passJitter(pixel, pass, 1)), passJitter(pixel, pass, 2)};
}

}  // namespace topovol
