// The marcher's reads at a point: the gradient from one read of 32 voxels against central
// differences of trilinear interpolation.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "render/ray_sample.h"

using namespace topovol;

TEST_CASE("the gradient is the central differences of the trilinear interpolant", "[render]") {
  constexpr int kSide = 12;
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(-1000, 1000), position(1, kSide - 2 - 1e-3f);
  std::vector<float> block(kSide * kSide * kSide);
  for (float& v : block) v = value(random);
  std::vector<uint8_t> bytes(block.size());
  for (size_t i = 0; i < block.size(); ++i) bytes[i] = uint8_t(std::lround(std::abs(block[i])) % 256);
  const Vec3 spacing{1, 0.5, 2};
  for (int i = 0; i < 2000; ++i) {
    const std::array<float, 3> q{position(random), position(random), position(random)};
    const Vec3 g = march::gradientAt(block.data(), kSide, q, spacing), b = march::gradientAt(bytes.data(), kSide, q, spacing);
    for (int a = 0; a < 3; ++a) {
      std::array<float, 3> up = q, down = q;
      up[a] += 1, down[a] -= 1;
      const double expected = (double(march::trilinear(block.data(), kSide, up[0], up[1], up[2])) -
                               double(march::trilinear(block.data(), kSide, down[0], down[1], down[2]))) /
                              (2 * spacing[a]);
      const double bytesExpected = (double(march::trilinear(bytes.data(), kSide, up[0], up[1], up[2])) -
                                    double(march::trilinear(bytes.data(), kSide, down[0], down[1], down[2]))) /
                                   (2 * spacing[a]);
      INFO("q " << q[0] << " " << q[1] << " " << q[2] << ", axis " << a);
      CHECK(std::abs(g[a] - expected) <= 1e-3);  // float rounding of values up to 1000
      CHECK(std::abs(b[a] - bytesExpected) <= 1e-3);
    }
  }
}
