// What the path tracer samples besides distances: its random numbers, the Henyey-Greenstein phase
// function, directions in the sun's cone, and the sky (internal to render/path_tracer.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "render/environment_map.h"
#include "topology/base/base.h"

namespace topovol::path {

constexpr double kPi = 3.14159265358979323846;

// The random numbers of one pixel's path in one pass: the i-th is a hash of (pixel, pass, i), so a
// pass's image depends on the scene and the pass number alone, never on threads or tiles.
class PathRandom {
 public:
  PathRandom(uint64_t pixel, int pass) : seed_(mixBits(mixBits(pixel) ^ (uint64_t(pass) << 32))) {}
  double next() { return unitInterval(mixBits(seed_ ^ (0xd1b54a32d192ed03ull * ++count_))); }  // in [0, 1)

 private:
  uint64_t seed_;
  uint64_t count_ = 0;
};

// Two unit vectors that make an orthonormal frame with unit n (Duff et al. 2017).
inline void frameAround(const Vec3& n, Vec3& a, Vec3& b) {
  const double sign = std::copysign(1.0, n[2]);
  const double p = -1 / (sign + n[2]), q = n[0] * n[1] * p;
  a = {1 + sign * n[0] * n[0] * p, sign * q, -sign * n[0]};
  b = {q, sign + n[1] * n[1] * p, -n[1]};
}

// The unit vector at angle acos(cosTheta) from unit n, turned by phi about it.
inline Vec3 around(const Vec3& n, double cosTheta, double phi) {
  Vec3 a, b;
  frameAround(n, a, b);
  const double sinTheta = std::sqrt(std::max(0.0, 1 - cosTheta * cosTheta));
  const double x = sinTheta * std::cos(phi), y = sinTheta * std::sin(phi);
  Vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = x * a[i] + y * b[i] + cosTheta * n[i];
  return normalized(out);
}

// Henyey-Greenstein: the density over directions of scattering by angle theta from the direction
// of travel (cosTheta = dot(travel, out)); g > 0 scatters forward.
inline double henyeyGreenstein(double g, double cosTheta) {
  const double d = 1 + g * g - 2 * g * cosTheta;
  return (1 - g * g) / (4 * kPi * d * std::sqrt(d));
}

// A direction drawn from Henyey-Greenstein about `travel` (unit) with numbers u1, u2 in [0, 1); the
// cosine by inverting its distribution (isotropic where |g| is too small for that to be exact).
inline Vec3 sampleHenyeyGreenstein(const Vec3& travel, double g, double u1, double u2) {
  double cosTheta;
  if (std::abs(g) < 1e-3) {
    cosTheta = 1 - 2 * u1;
  } else {
    const double s = (1 - g * g) / (1 - g + 2 * g * u1);
    cosTheta = std::clamp((1 + g * g - s * s) / (2 * g), -1.0, 1.0);
  }
  return around(travel, cosTheta, 2 * kPi * u2);
}

// A direction uniform in the cone of half-angle acos(cosMax) about unit `axis`.
inline Vec3 sampleCone(const Vec3& axis, double cosMax, double u1, double u2) {
  return around(axis, 1 - u1 * (1 - cosMax), 2 * kPi * u2);
}

inline bool isBlack(const std::array<float, 3>& c) { return !(c[0] > 0 || c[1] > 0 || c[2] > 0); }

// The sky's radiance along unit direction d, times `strength`: the map's along d turned about +z by
// (cosTurn, sinTurn), or without one top (d = +z) to bottom (d = -z), linear in d's z.
struct Sky {
  std::array<float, 3> top{0, 0, 0}, bottom{0, 0, 0};
  const EnvironmentMap* map = nullptr;
  float strength = 1;
  double cosTurn = 1, sinTurn = 0;

  bool dark() const {
    return !(strength > 0) || (!map && isBlack(top) && isBlack(bottom));
  }
  std::array<float, 3> operator()(const Vec3& d) const {
    std::array<float, 3> c;
    if (map) {
      c = (*map)({cosTurn * d[0] - sinTurn * d[1], sinTurn * d[0] + cosTurn * d[1], d[2]});
    } else {
      const float w = float(std::clamp(0.5 * (d[2] + 1), 0.0, 1.0));
      c = {bottom[0] * (1 - w) + top[0] * w, bottom[1] * (1 - w) + top[1] * w, bottom[2] * (1 - w) + top[2] * w};
    }
    for (float& x : c) x *= strength;
    return c;
  }
};

}  // namespace topovol::path
