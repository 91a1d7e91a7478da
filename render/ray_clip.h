// Rays against the volume's box, in index space: where they cross it, and whether Embree can take
// them (shared by the marcher and the path tracer).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "topology/base/base.h"

namespace topovol {

// The slab intersection of a ray with the index-space box [lo, hi] (t >= 0).
inline bool clipToBox(const Vec3& org, const Vec3& dir, const Vec3& lo, const Vec3& hi, double& t0, double& t1) {
  t0 = 0;
  t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0) {
      if (org[a] < lo[a] || org[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - org[a]) / dir[a], tb = (hi[a] - org[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

// The same with the volume's box [-0.5, dims - 0.5].
inline bool clipToVolume(const Vec3& org, const Vec3& dir, const std::array<int64_t, 3>& dims, double& t0, double& t1) {
  return clipToBox(org, dir, {-0.5, -0.5, -0.5}, {double(dims[0]) - 0.5, double(dims[1]) - 0.5, double(dims[2]) - 0.5},
                   t0, t1);
}

// Whether Embree can take the ray in float (its limit is 1.8e18 on every coordinate): one it cannot
// (a camera far beyond kMaxCameraCoordinate, which scene files refuse) is not traced.
inline bool fitsFloatRay(const Vec3& org, const Vec3& dir, double t1) {
  constexpr double kLimit = 1e18;
  for (int a = 0; a < 3; ++a)
    if (!(std::abs(org[a]) < kLimit && std::abs(dir[a]) < kLimit)) return false;
  return t1 < kLimit;
}

}  // namespace topovol
