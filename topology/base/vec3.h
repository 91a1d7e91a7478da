// A point or direction in world or index space, and the few operations on it the layers share.
#pragma once

#include <array>
#include <cmath>

namespace topovol {

using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double length(const Vec3& a) { return std::sqrt(dot(a, a)); }
// a / |a|; not finite for a zero vector (callers that can meet one test the length first).
inline Vec3 normalized(const Vec3& a) {
  const double n = length(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}

}  // namespace topovol
