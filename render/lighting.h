// Blinn-Phong lighting of a ray's samples: the specular power without powf, and the factor and term
// a sample's colour takes (internal to the marcher).
#pragma once

#include <array>
#include <cmath>

#include "topology/base/base.h"

namespace topovol {

// x^n for x in [0, 1] and the scene's shininess n >= 1 (scene files allow up to 1e4): by repeated
// squaring where n is whole (the usual 32: five multiplications; relative error about n float
// ulps, 4e-6 at 32), else powf. Below the x where x^n falls under 1e-9 (far beneath a colour's
// rounding) it is 0, which keeps the squaring out of subnormal numbers (each of those costs a
// hundred cycles or more).
class SpecularPower {
 public:
  explicit SpecularPower(float n = 32)
      : n_(n), whole_(n == std::floor(n) && n >= 1 && n <= 65535 ? unsigned(n) : 0),
        below_(std::pow(1e-9f, 1 / n)) {}

  unsigned whole() const { return whole_; }  // n if it is a whole number (squaring), else 0 (powf)
  float below() const { return below_; }     // x^n is taken as 0 for x <= below()

  float operator()(float x) const {
    if (!(x > below_)) return 0;  // NaN too
    if (!whole_) return std::pow(x, n_);
    float out = 1;
    for (unsigned n = whole_;; x *= x) {
      if (n & 1) out *= x;
      if (!(n >>= 1)) return out;
    }
  }

 private:
  float n_;
  unsigned whole_;  // n if it is a whole number, else 0
  float below_;
};

// The factor and term a sample's colour takes under the light: colour * diffuse + specular.
struct Lighting {
  float diffuse = 1, specular = 0;  // unlit
  std::array<float, 3> apply(const std::array<float, 3>& c) const {
    return {c[0] * diffuse + specular, c[1] * diffuse + specular, c[2] * diffuse + specular};
  }
};

// Blinn-Phong with a two-sided normal (isosurfaces in a volume have no outside) along the field's
// gradient, for unit vectors towards the light and halfway between it and the eye. A flat field
// (no normal) is left unlit.
inline Lighting blinnPhong(const Vec3& gradient, const Vec3& towardsLight, const Vec3& halfway, float ambient,
                           float diffuse, float specular, const SpecularPower& power) {
  const double norm = length(gradient);
  if (!(norm > 0) || !std::isfinite(norm)) return {};
  const double inverse = 1 / norm;
  const float nl = float(std::abs(dot(gradient, towardsLight)) * inverse);
  const float nh = float(std::abs(dot(gradient, halfway)) * inverse);
  return {ambient + diffuse * nl, specular > 0 ? specular * power(nh) : 0.0f};
}

}  // namespace topovol
