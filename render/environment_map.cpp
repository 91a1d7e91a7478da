// The environment map's reading and lookup.
#include "render/environment_map.h"

#include <algorithm>
#include <cmath>

namespace topovol {

EnvironmentMap EnvironmentMap::read(const std::string& path) {
  EnvironmentMap map{readLinearImage(path)};
  const Image& im = map.image;
  for (size_t i = 0; i < im.rgb.size(); ++i) {
    const float c = im.rgb[i];
    if (c >= 0 && std::isfinite(c)) continue;
    const size_t p = i / 3;
    throw InputError(path + ": pixel (" + std::to_string(p % size_t(im.width)) + ", " +
                     std::to_string(p / size_t(im.width)) + ") has radiance " + shortNumber(c) +
                     "; an environment map's must be finite and >= 0");
  }
  return map;
}

std::array<float, 3> EnvironmentMap::operator()(const Vec3& d) const {
  constexpr double kPi = 3.14159265358979323846;
  const int w = image.width, h = image.height;
  const double u = 0.5 - std::atan2(d[1], d[0]) / (2 * kPi), v = std::acos(std::clamp(d[2], -1.0, 1.0)) / kPi;
  // Pixel i's centre sits at (i + 0.5) / size.
  const double x = u * w - 0.5, y = std::clamp(v * h - 0.5, 0.0, double(h - 1));
  const double x0 = std::floor(x), y0 = std::floor(y);
  const float fx = float(x - x0), fy = float(y - y0);
  const auto wrap = [w](int64_t i) { return int((i % w + w) % w); };
  const int xa = wrap(int64_t(x0)), xb = wrap(int64_t(x0) + 1);
  const int ya = int(y0), yb = std::min(ya + 1, h - 1);
  std::array<float, 3> out;
  for (int c = 0; c < 3; ++c) {
    const float top = image.pixel(xa, ya)[c] * (1 - fx) + image.pixel(xb, ya)[c] * fx;
    const float bottom = image.pixel(xa, yb)[c] * (1 - fx) + image.pixel(xb, yb)[c] * fx;
    out[c] = top * (1 - fy) + bottom * fy;
  }
  return out;
}

}  // namespace topovol
