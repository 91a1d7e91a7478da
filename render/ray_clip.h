// Rays against the volume's box, in index space: where they cross it, and whether Embree can take
// them (shared by the marcher and the path tracer).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "topology/base/base.h"

namespace topovol {

// The slab intersection of a ray with the volume's index-space box [-0.5, dims - 0.5].
inline bool clipToVolume(const Vec3& org, const Vec3& dir, const std::array<int64_t, 3>& dims, double& t0, double& t1) {
  t0 = 0;
  t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = double(dims[a]) - 0.5;
    if (dir[a] == 0) {
      if (org[a] < lo || org[a] > hi) return false;
      continue;
    }
    double ta = (lo - org[a]) / dir[a], tb = (hi - org[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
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
