// A field with a closed form along any ray, and the emission-absorption integral along a ray by
// fine quadrature of the transfer function itself: the render tests' independent reference.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "render/scene/transfer_function.h"
#include "tests/support/test_volumes.h"
#include "topology/base/base.h"

namespace topovol::test {

constexpr int kSide = 24;

// f = x over a kSide^3 cube: trilinear interpolation of the clamped grid gives f(clamp(x)) exactly.
inline Volume rampAlongX() {
  return floatVolume({kSide, kSide, kSide}, [](int x, int, int) { return float(x); });
}

inline double fieldAt(const Vec3& p) { return std::clamp(p[0], 0.0, double(kSide - 1)); }

// The ray's extent inside the volume's box [-0.5, kSide - 0.5]^3 (world = index here).
inline bool clip(const Vec3& eye, const Vec3& dir, double& t0, double& t1) {
  t0 = 0, t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    double ta = (-0.5 - eye[a]) / dir[a], tb = (kSide - 0.5 - eye[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta), t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

// What the ray gathers: sum over channels of colour * extinction * transmittance, and the opacity.
struct Integral {
  std::array<double, 3> rgb{0, 0, 0};
  double alpha = 0;
};

// Midpoint quadrature at 1/perVoxel voxel of the field `field(p)`, extinction per voxel
// tau = -ln(1 - opacity) * densityScale.
template <class F>
Integral integrate(const TransferFunction& tf, const Vec3& eye, const Vec3& dir, F&& field, double densityScale = 1,
                   int perVoxel = 1000) {
  Integral out;
  double t0, t1;
  if (!clip(eye, dir, t0, t1)) return out;
  const int n = int(std::ceil((t1 - t0) * perVoxel));
  const double dt = (t1 - t0) / n;
  double depth = 0;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + (i + 0.5) * dt;
    const Rgba e = evaluate(tf, field(Vec3{eye[0] + t * dir[0], eye[1] + t * dir[1], eye[2] + t * dir[2]}));
    const double tau = -std::log(1 - double(e.alpha)) * densityScale;
    const double weight = std::exp(-depth) * tau * dt;
    for (int c = 0; c < 3; ++c) out.rgb[c] += weight * e.rgb[c];
    depth += tau * dt;
  }
  out.alpha = 1 - std::exp(-depth);
  return out;
}

}  // namespace topovol::test
