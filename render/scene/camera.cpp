// Camera math: primary ray directions and the default framing view.
#include "render/scene/camera.h"

#include <cmath>
#include <numbers>

namespace topovol {

namespace {}  // namespace

std::array<Vec3, 2> worldBounds(const Volume& v) {
  std::array<Vec3, 2> box;
  for (int a = 0; a < 3; ++a) {
    const double ends[2] = {v.origin[a] - 0.5 * v.spacing[a], v.origin[a] + (double(v.dims[a]) - 0.5) * v.spacing[a]};
    box[0][a] = std::min(ends[0], ends[1]);
    box[1][a] = std::max(ends[0], ends[1]);
  }
  return box;
}

Camera frameVolume(const Volume& volume, double fovDegrees) {
  const auto [lo, hi] = worldBounds(volume);
  const Vec3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
  const Vec3 half = sub(hi, centre);
  const double radius = length(half);
  const double distance = 1.05 * radius / std::sin(fovDegrees * std::numbers::pi / 360);
  const Vec3 from = normalized({1.0, -1.6, 0.9});
  Camera c;
  c.target = centre;
  c.eye = {centre[0] + distance * from[0], centre[1] + distance * from[1], centre[2] + distance * from[2]};
  c.up = {0, 0, 1};
  c.fovDegrees = fovDegrees;
  return c;
}

PinholeCamera::PinholeCamera(const Camera& c, int width, int height) : eye_(c.eye), width_(width), height_(height) {
  forward_ = normalized(sub(c.target, c.eye));
  right_ = normalized(cross(forward_, c.up));
  up_ = cross(right_, forward_);
  scaleY_ = std::tan(c.fovDegrees * std::numbers::pi / 360);
  scaleX_ = scaleY_ * width / height;
}

Vec3 PinholeCamera::direction(double px, double py) const {
  const double x = (2 * px / width_ - 1) * scaleX_, y = (1 - 2 * py / height_) * scaleY_;
  return normalized({forward_[0] + x * right_[0] + y * up_[0], forward_[1] + x * right_[1] + y * up_[1],
                     forward_[2] + x * right_[2] + y * up_[2]});
}

}  // namespace topovol
