// Camera math: primary ray directions, the default framing view and the camera moves.
#include "render/scene/camera.h"

#include <cmath>
#include <numbers>

namespace topovol {

namespace {

Vec3 rotated(const Vec3& v, const Vec3& axis, double radians) {  // Rodrigues, axis a unit vector
  const double c = std::cos(radians), s = std::sin(radians);
  const double d = dot(v, axis);
  const Vec3 x = cross(axis, v);
  Vec3 out;
  for (int a = 0; a < 3; ++a) out[a] = v[a] * c + x[a] * s + axis[a] * d * (1 - c);
  return out;
}

}  // namespace

void orbit(Camera& c, double azimuthDegrees, double elevationDegrees) {
  Vec3 offset = sub(c.eye, c.target);
  const Vec3 up = normalized(c.up);
  offset = rotated(offset, up, azimuthDegrees * std::numbers::pi / 180);
  const Vec3 right = normalized(cross(up, offset));
  const Vec3 raised = rotated(offset, right, elevationDegrees * std::numbers::pi / 180);
  const Vec3 dir = normalized(raised);
  if (std::abs(dot(dir, up)) < 0.98) offset = raised;
  for (int a = 0; a < 3; ++a) c.eye[a] = c.target[a] + offset[a];
}

void zoom(Camera& c, double factor) {
  Camera zoomed = c;
  for (int a = 0; a < 3; ++a) zoomed.eye[a] = c.target[a] + (c.eye[a] - c.target[a]) * factor;
  for (double x : zoomed.eye)
    if (!(std::abs(x) <= kMaxCameraCoordinate)) return;
  if (zoomed.eye != c.target) c = zoomed;
}

std::array<Vec3, 2> worldBounds(const Volume& v) {
  std::array<Vec3, 2> box;
  for (int a = 0; a < 3; ++a) {
    const double ends[2] = {v.origin[a] - 0.5 * v.spacing[a], v.origin[a] + (double(v.dims[a]) - 0.5) * v.spacing[a]};
    box[0][a] = std::min(ends[0], ends[1]);
    box[1][a] = std::max(ends[0], ends[1]);
  }
  return box;
}

Camera frameVolume(const Volume& volume, double fovDegrees) { return frameBox(worldBounds(volume), fovDegrees); }

Camera frameBox(const std::array<Vec3, 2>& box, double fovDegrees) {
  const auto [lo, hi] = box;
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
