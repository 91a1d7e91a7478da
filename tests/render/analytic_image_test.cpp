// Images checked against the emission-absorption integral computed another way: along each pixel's
// ray (the renderer's own rays, pass by pass), the integral of colour times extinction times
// transmittance by fine quadrature of the field and the transfer function itself (not the table),
// and Blinn-Phong lighting in closed form where the field's gradient is constant; point samples
// against pre-integrated steps on a round bump's trilinear field, smooth and with a thin shell.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>

#include "render/pixel_ray.h"
#include "render/scene/camera.h"
#include "render/scene/transfer_function.h"
#include "tests/support/ramp_integral.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

namespace {

Scene rampScene(const Volume& v, double step, bool shading) {
  Scene s = sceneFor(v);
  s.defaultTransferFunction = ramp(0, kSide - 1, 0.08);  // viridis; opacity 0 -> 0.08 per voxel
  s.render.step = step;
  s.render.shading = shading;
  s.render.width = s.render.height = 24;
  s.camera = Camera{{11.5, -40, 30}, {11.5, 11.5, 11.5}, {0, 0, 1}, 40};
  return s;
}

// The pixel's colour (N = 3) or opacity (N = 1).
template <size_t N> std::array<double, N> channels(const Image& image, int x, int y) {
  std::array<double, N> out;
  if constexpr (N == 1) {
    out[0] = image.alpha[size_t(y) * image.width + x];
  } else {
    for (size_t k = 0; k < N; ++k) out[k] = image.pixel(x, y)[k];
  }
  return out;
}

// The largest and the mean difference, over pixels and channels, between `passes` passes of the
// scene and the mean of `expected(ray)` over the same rays: colours, or opacities if it returns one.
template <class F>
std::pair<double, double> difference(const Volume& v, const Scene& s, int passes, F&& expected, double litShare = 1.0 / 3) {
  constexpr size_t N = std::tuple_size_v<decltype(expected(Vec3{}, Vec3{}))>;
  const Segmented seg = segment(v, s);
  Renderer r(v, seg.segmentation, s);
  for (int p = 0; p < passes; ++p) r.renderPass();
  const Image image = r.image();
  const PinholeCamera camera(r.camera(), s.render.width, s.render.height);
  double largest = 0, sum = 0;
  int lit = 0;
  for (int y = 0; y < s.render.height; ++y)
    for (int x = 0; x < s.render.width; ++x) {
      std::array<double, N> mean{};
      for (int p = 1; p <= passes; ++p) {
        const std::array<double, N> c = expected(pixelRay(camera, s.render.width, x, y, p).direction, camera.eye());
        for (size_t k = 0; k < N; ++k) mean[k] += c[k] / passes;
      }
      double total = 0;
      for (double m : mean) total += m;
      lit += total > 0.05;
      const std::array<double, N> pixel = channels<N>(image, x, y);
      for (size_t k = 0; k < N; ++k) {
        const double d = std::abs(pixel[k] - mean[k]);
        largest = std::max(largest, d), sum += d;
      }
    }
  REQUIRE(lit > litShare * s.render.width * s.render.height);  // the cube fills much of the view
  return {largest, sum / (double(N) * s.render.width * s.render.height)};
}

// The opacity one step adds at most: the largest error a step's placement along a ray can make.
double oneStep(double step) { return 1 - std::pow(1 - 0.08, step); }

}  // namespace

TEST_CASE("a pixel is the emission-absorption integral along its ray", "[render]") {
  const Volume v = rampAlongX();
  double previousMean = INFINITY;
  for (double step : {1.0, 0.5, 0.25, 0.125}) {
    const Scene s = rampScene(v, step, false);
    const auto [largest, mean] = difference(v, s, 4, [&](const Vec3& dir, const Vec3& eye) {
      return integrate(s.defaultTransferFunction, eye, dir, fieldAt).rgb;
    });
    INFO("step " << step << ": largest " << largest << ", mean " << mean);
    // Samples at fixed points of a ray stand each for one step: each of the ray's two ends is
    // off by up to a step's opacity.
    CHECK(largest <= 2 * oneStep(step));
    CHECK(mean <= 0.25 * oneStep(step));
    CHECK(mean < previousMean);  // converging as the step shrinks
    previousMean = mean;
  }
}

TEST_CASE("a pixel's opacity is the integral's, shaded or not, and 0 off the volume", "[render]") {
  const Volume v = rampAlongX();
  for (bool shading : {false, true}) {
    const Scene s = rampScene(v, 0.25, shading);
    const auto [largest, mean] = difference(v, s, 4, [&](const Vec3& dir, const Vec3& eye) {
      return std::array<double, 1>{integrate(s.defaultTransferFunction, eye, dir, fieldAt).alpha};
    });
    INFO((shading ? "shaded" : "unshaded") << ": largest " << largest << ", mean " << mean);
    CHECK(largest <= 2 * oneStep(0.25));
    CHECK(mean <= 0.25 * oneStep(0.25));
  }
}

TEST_CASE("Blinn-Phong shading of a field with a constant gradient is its closed form", "[render]") {
  const Volume v = rampAlongX();
  for (double shininess : {32.0, 7.0, 10.5, 1.0}) {
    Scene s = rampScene(v, 0.25, true);
    // Seen and lit from -x, so that the half vector lies near the normal: a strong highlight.
    s.camera = Camera{{-34, 4, 28}, {11.5, 11.5, 11.5}, {0, 0, 1}, 40};
    s.render.light = Light{{1, 0.25, -0.35}, 0.25, 0.6, 0.4, shininess};
    const Light& l = s.render.light;
    const Vec3 towardsLight = normalized({-l.direction[0], -l.direction[1], -l.direction[2]});
    double highlight = 0;  // the largest specular term a pixel takes
    const auto [largest, mean] = difference(v, s, 4, [&](const Vec3& dir, const Vec3& eye) {
      // The normal is +-x everywhere (two-sided): |n.l| and |n.h| are the x components.
      const Vec3 h = normalized({towardsLight[0] - dir[0], towardsLight[1] - dir[1], towardsLight[2] - dir[2]});
      const double diffuse = l.ambient + l.diffuse * std::abs(towardsLight[0]);
      const double specular = l.specular * std::pow(std::abs(h[0]), l.shininess);
      const Integral in = integrate(s.defaultTransferFunction, eye, dir, fieldAt);
      highlight = std::max(highlight, specular * in.alpha);
      return std::array<double, 3>{in.rgb[0] * diffuse + specular * in.alpha, in.rgb[1] * diffuse + specular * in.alpha,
                                   in.rgb[2] * diffuse + specular * in.alpha};
    });
    INFO("shininess " << shininess << ": largest " << largest << ", mean " << mean << ", highlight " << highlight);
    CHECK(highlight > 0.05);
    const double lightest = l.ambient + l.diffuse + l.specular;  // the largest factor a colour takes
    CHECK(largest <= 2 * lightest * oneStep(0.25));
    CHECK(mean <= 0.25 * lightest * oneStep(0.25));
  }
}

namespace {

// A round bump, 1 at the cube's centre and 0 from 10 voxels out (so at every face): its trilinear
// interpolant, which the renderer samples, is curved along a ray.
float bumpAt(int x, int y, int z) {
  const double c = 0.5 * (kSide - 1), r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
  return float(std::max(0.0, 1 - r / 10));
}

// The bump's trilinear interpolant (of the clamped grid) at index-space point p.
double bumpFieldAt(const Vec3& p) {
  std::array<int, 3> lo;
  std::array<double, 3> f;
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(p[a], 0.0, double(kSide - 1));
    lo[a] = std::min(int(x), kSide - 2), f[a] = x - lo[a];
  }
  double value = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    value += (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]) *
             bumpAt(lo[0] + dx, lo[1] + dy, lo[2] + dz);
  }
  return value;
}

// Point-sampled and pre-integrated errors (largest, mean) of the bump under `tf`.
std::array<std::pair<double, double>, 2> bumpErrors(const TransferFunction& tf, double step, double litShare) {
  const Volume v = floatVolume({kSide, kSide, kSide}, bumpAt);
  Scene s = rampScene(v, step, false);
  s.defaultTransferFunction = tf;
  auto exact = [&](const Vec3& dir, const Vec3& eye) { return integrate(tf, eye, dir, bumpFieldAt).rgb; };
  const auto point = difference(v, s, 4, exact, litShare);
  s.render.classification = RenderSettings::Classification::Preintegrated;
  return {point, difference(v, s, 4, exact, litShare)};
}

}  // namespace

TEST_CASE("pre-integrated steps converge to the integral, and on a smooth field point samples are closer", "[render]") {
  // A smooth field under a smooth ramp: point samples, equally spaced over an integrand that fades
  // to 0 at both ends, converge faster than the order of their rule; pre-integration takes the
  // field as linear between samples, which the bump is not, and converges as the square of the
  // step.
  const TransferFunction tf = ramp(0, 1, 0.25);  // viridis; opacity 0 -> 0.25 per voxel
  double previousMean = INFINITY;
  for (double step : {0.5, 1.0, 2.0, 4.0}) {
    const auto [point, integrated] = bumpErrors(tf, step, 0.05);
    INFO("step " << step << ": largest " << integrated.first << ", mean " << integrated.second << "; point "
                 << point.first << ", " << point.second);
    CHECK(integrated.first <= 0.25 * (1 - std::pow(0.75, step)));  // a quarter of one step's opacity
    if (std::isfinite(previousMean)) CHECK(integrated.second > 3 * previousMean);  // second order
    CHECK(integrated.second > point.second);
    previousMean = integrated.second;
  }
}

TEST_CASE("pre-integrated steps keep a feature thinner than a step", "[render]") {
  TransferFunction tf = ramp(0, 1, 0.6);
  // Only the values 0.5 to 0.52 are visible: a shell about a fifth of a voxel thick.
  tf.opacity = {{0, 0}, {0.5, 0}, {0.5001, 0.6}, {0.52, 0.6}, {0.5201, 0}};
  for (double step : {1.0, 2.0, 4.0}) {
    const auto [point, integrated] = bumpErrors(tf, step, 0.05);
    INFO("step " << step << ": largest " << integrated.first << ", mean " << integrated.second << "; point "
                 << point.first << ", " << point.second);
    CHECK(integrated.first < point.first);
    CHECK(integrated.second < point.second / 2);
  }
}
