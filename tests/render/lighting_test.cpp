// The specular power against std::pow, and Blinn-Phong's factor and term.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/lighting.h"

using namespace topovol;

TEST_CASE("the specular power is x^n for whole and fractional n, 0 where that is below 1e-9", "[render]") {
  for (float n : {1.0f, 2.0f, 3.0f, 7.0f, 10.5f, 32.0f, 33.0f, 100.0f, 1000.5f, 10000.0f}) {
    const SpecularPower power(n);
    for (int i = 0; i <= 4096; ++i) {
      const float x = i / 4096.0f;
      const double expected = std::pow(double(x), double(n));
      INFO("x " << x << ", n " << n);
      // Each squaring doubles the relative error so far: about n float ulps in all (for n = 32,
      // 4e-6: far beneath a colour's rounding).
      if (expected >= 1e-9)
        CHECK(std::abs(power(x) - expected) <= (4 + n) * 1.2e-7 * expected);
      else
        CHECK(power(x) <= 1e-9);
    }
  }
  CHECK(SpecularPower(32)(NAN) == 0);
}

TEST_CASE("Blinn-Phong takes the two-sided normal along the gradient, and a flat field stays unlit", "[render]") {
  const SpecularPower power(2);
  const Vec3 light{0, 0, 1}, halfway{0, 0.6, 0.8};
  for (double sign : {1.0, -1.0}) {
    const Lighting l = blinnPhong({0, 0, sign * 5}, light, halfway, 0.2f, 0.5f, 0.3f, power);
    CHECK(l.diffuse == Approx(0.7));
    CHECK(l.specular == Approx(0.3 * 0.64));
  }
  for (const Vec3& flat : {Vec3{0, 0, 0}, Vec3{NAN, 0, 0}, Vec3{INFINITY, 0, 0}}) {
    const Lighting l = blinnPhong(flat, light, halfway, 0.2f, 0.5f, 0.3f, power);
    CHECK(l.diffuse == 1);
    CHECK(l.specular == 0);
  }
}
