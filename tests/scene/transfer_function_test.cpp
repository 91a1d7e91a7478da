// Transfer functions: interpolation, clamping, named maps, validation, and opacity correction at
// the extremes.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/scene/transfer_function.h"

using namespace topovol;

TEST_CASE("opacity and colour interpolate linearly and clamp outside", "[scene]") {
  TransferFunction tf;
  tf.opacity = {{10, 0.0}, {20, 1.0}, {30, 0.5}};
  tf.color = {{0, {0, 0, 0}}, {100, {1, 1, 1}}};
  CHECK(evaluate(tf, 15).alpha == Approx(0.5));
  CHECK(evaluate(tf, 25).alpha == Approx(0.75));
  CHECK(evaluate(tf, -1e30).alpha == 0.0f);
  CHECK(evaluate(tf, 1e30).alpha == Approx(0.5));
  CHECK(evaluate(tf, 30).alpha == Approx(0.5));
  // Grey 0.5 in sRGB is 0.214 linear.
  CHECK(evaluate(tf, 50).rgb[0] == Approx(0.2140).epsilon(1e-3));
  CHECK(evaluate(tf, 100).rgb[1] == Approx(1.0));
  // A step in the opacity: two points at the same value.
  tf.opacity = {{0, 0.0}, {5, 0.0}, {5, 1.0}, {9, 1.0}};
  CHECK(evaluate(tf, 4.999).alpha == 0.0f);
  CHECK(evaluate(tf, 5.001).alpha == 1.0f);
}

TEST_CASE("named colour maps span the given range", "[scene]") {
  for (const std::string& name : colorMapNames()) {
    std::vector<ColorPoint> points;
    REQUIRE(namedColorMap(name, -2, 6, points));
    CHECK(points.front().value == -2);
    CHECK(points.back().value == 6);
    TransferFunction tf{{{0, 1}}, points, name};
    CHECK(validateTransferFunction(tf).empty());
  }
  std::vector<ColorPoint> viridis;
  namedColorMap("viridis", 0, 1, viridis);
  CHECK(viridis.front().srgb[0] == Approx(0.267004));  // matplotlib's first and last entries
  CHECK(viridis.back().srgb[1] == Approx(0.906157));
  std::vector<ColorPoint> unused;
  CHECK_FALSE(namedColorMap("jet", 0, 1, unused));
}

TEST_CASE("invalid transfer functions say what is wrong", "[scene]") {
  TransferFunction tf{{{0, 0.5}}, {{0, {0, 0, 0}}}, ""};
  CHECK(validateTransferFunction(tf).empty());
  tf.opacity = {};
  CHECK_THAT(validateTransferFunction(tf), Catch::Contains("no points"));
  tf.opacity = {{1, 0.5}, {0, 0.5}};
  CHECK_THAT(validateTransferFunction(tf), Catch::Contains("must not decrease"));
  tf.opacity = {{0, 1.5}};
  CHECK_THAT(validateTransferFunction(tf), Catch::Contains("[0, 1]"));
  tf.opacity = {{std::numeric_limits<double>::quiet_NaN(), 0.5}};
  CHECK_THAT(validateTransferFunction(tf), Catch::Contains("not finite"));
  tf.opacity = {{0, 0.5}};
  tf.color = {{0, {0, 2, 0}}};
  CHECK_THAT(validateTransferFunction(tf), Catch::Contains("color point 0"));
}

TEST_CASE("opacity correction is exact at the extremes", "[scene]") {
  CHECK(correctOpacity(0.3f, 1.0f) == Approx(0.3f));
  CHECK(correctOpacity(0.3f, 2.0f) == Approx(1 - 0.7 * 0.7));
  // Composing two half steps equals one whole step.
  const float half = correctOpacity(0.6f, 0.5f);
  CHECK(1 - (1 - half) * (1 - half) == Approx(0.6f));
  // Tiny opacities keep their relative precision (a naive 1 - pow(1 - a, r) gives 0 here).
  CHECK(correctOpacity(1e-9f, 0.25f) == Approx(0.25e-9f).epsilon(1e-6));
  CHECK(correctOpacity(1e-30f, 1e-4f) > 0.0f);
  // Near one, and at one.
  CHECK(correctOpacity(1.0f - 1e-7f, 100.0f) <= 1.0f);
  CHECK(correctOpacity(1.0f, 1e-4f) == 1.0f);
  CHECK(correctOpacity(1.0f, 100.0f) == 1.0f);
  // Nothing over no distance; huge steps saturate without overflow.
  CHECK(correctOpacity(0.5f, 0.0f) == 0.0f);
  CHECK(correctOpacity(0.5f, 1e30f) == 1.0f);
  for (float a : {0.0f, 1e-20f, 0.001f, 0.5f, 0.999f, 1.0f})
    for (float r : {1e-6f, 1e-3f, 1.0f, 16.0f, 1e6f}) {
      const float c = correctOpacity(a, r);
      CHECK(std::isfinite(c));
      CHECK(c >= 0.0f);
      CHECK(c <= 1.0f);
    }
}

TEST_CASE("sRGB curves invert each other", "[scene]") {
  for (float c : {0.0f, 0.001f, 0.04f, 0.2f, 0.5f, 0.9f, 1.0f})
    CHECK(linearToSrgb(srgbToLinear(c)) == Approx(c).margin(1e-6));
}
