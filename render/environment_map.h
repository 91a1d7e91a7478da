// Radiance by direction from an equirectangular (latitude-longitude) image with +z up, looked up as
// Blender's Environment Texture looks up an image (default mapping, linear interpolation), so that
// an exported scene is lit alike in Cycles: the path tracer's sky from a file (render.path.sky.map).
#pragma once

#include <array>
#include <string>

#include "render/image.h"
#include "topology/base/base.h"

namespace topovol {

struct EnvironmentMap {
  Image image;  // linear RGB radiance; the top row looks along +z, the bottom row along -z

  // Reads an EXR file (readLinearImage); throws InputError naming it if a pixel is negative or not
  // finite.
  static EnvironmentMap read(const std::string& path);

  // The radiance along unit d: the image at u = 0.5 - atan2(d.y, d.x) / 2pi (so +x looks at the
  // middle column, +y at a quarter) and v = acos(d.z) / pi from the top, bilinear between pixel
  // centres, wrapping around in u and clamped at the poles.
  std::array<float, 3> operator()(const Vec3& d) const;
};

}  // namespace topovol
