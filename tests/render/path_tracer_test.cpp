// The path tracer against independent references: transmittance (delta tracking's escapes) through
// a heterogeneous ramp against quadrature; single scattering of the sun (ratio-tracked shadows,
// Henyey-Greenstein) in a homogeneous cube against quadrature of its closed form; the white
// furnace; an infinite medium's emission and albedo in closed form; emission alone against the
// emission-absorption integral and the marcher. Means are compared within four standard errors,
// estimated from the passes themselves. Then determinism across threads and numerical extremes.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include "render/path_sampling.h"
#include "render/path_tracer.h"
#include "render/pixel_ray.h"
#include "render/scene/camera.h"
#include "tests/support/ramp_integral.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

namespace {

// Quadrature steps per voxel for the expectations: their integrands are smooth (piecewise linear in
// the field), so 50 keep the midpoint rule's error far below the estimates' standard errors.
constexpr int kSteps = 50;

// One opacity and one grey (sRGB) over the ramp's values.
TransferFunction flat(double opacity, double grey) {
  TransferFunction tf;
  tf.opacity = {{0, opacity}, {kSide - 1.0, opacity}};
  tf.color = {{0, {grey, grey, grey}}, {kSide - 1.0, {grey, grey, grey}}};
  return tf;
}

// A path-traced scene of the ramp with no light at all (each test adds its own), seen from outside.
Scene dark(const Volume& v, const TransferFunction& tf) {
  Scene s = sceneFor(v);
  s.defaultTransferFunction = tf;
  s.render.mode = RenderSettings::Mode::Path;
  s.render.width = s.render.height = 24;
  s.camera = Camera{{11.5, -40, 30}, {11.5, 11.5, 11.5}, {0, 0, 1}, 40};
  s.render.path.sun = {0, 0, 0};
  s.render.path.skyTop = s.render.path.skyBottom = {0, 0, 0};
  s.render.path.maxBounces = 0;
  return s;
}

// What `passes` passes give against `expected(dir, eye)` on the same rays (the three channels
// summed): the mean per pixel and pass of both, and the standard error of the first, from how the
// passes scatter about the expectation.
struct Agreement {
  double mean = 0, expected = 0, standardError = 0;
  // (Plus float rounding, for estimates without variance.)
  bool within(double errors) const { return std::abs(mean - expected) <= errors * standardError + 1e-5 * std::abs(expected); }
};

Agreement agreement(const Volume& v, const Scene& s, int passes,
                    const std::function<double(const Vec3& dir, const Vec3& eye)>& expected) {
  const Segmented seg = segment(v, s);
  Renderer r(v, seg.segmentation, s);
  const PinholeCamera camera(r.camera(), s.render.width, s.render.height);
  const int pixels = s.render.width * s.render.height;
  std::vector<double> previous(size_t(pixels), 0.0);  // the running sum of each pixel's channels
  double sum = 0, sumExpected = 0, squares = 0;
  for (int p = 1; p <= passes; ++p) {
    r.renderPass();
    const Image image = r.image();
    for (int i = 0; i < pixels; ++i) {
      const double running = p * double(image.rgb[3 * i] + image.rgb[3 * i + 1] + image.rgb[3 * i + 2]);
      const double x = running - previous[size_t(i)];
      previous[size_t(i)] = running;
      const double e = expected(pixelRay(camera, s.render.width, i % s.render.width, i / s.render.width, p).direction,
                                camera.eye());
      sum += x, sumExpected += e, squares += (x - e) * (x - e);
    }
  }
  const double n = double(passes) * pixels;
  return {sum / n, sumExpected / n, std::sqrt(squares) / n};
}

// The distance from p along unit w to the ramp cube's faces (0 outside).
double exitDistance(const Vec3& p, const Vec3& w) {
  double t0, t1;
  return clip(p, w, t0, t1) ? t1 : 0;
}

}  // namespace

TEST_CASE("delta tracking: light through a homogeneous box is exp(-sigma d), through the ramp its quadrature",
          "[render][path]") {
  const Volume v = rampAlongX();
  for (bool homogeneous : {true, false})
    for (double scale : {1.0, 4.0}) {
      // Black: no scattering, so a path is lit only if it escapes.
      TransferFunction tf = homogeneous ? flat(0.05, 0) : ramp(0, kSide - 1, 0.08);
      tf.color = flat(0, 0).color;
      Scene s = dark(v, tf);
      s.render.background = {1, 1, 1};
      s.render.path.densityScale = scale;
      const double sigma = -std::log(1 - 0.05) * scale;  // per voxel, world = index here
      const Agreement a = agreement(v, s, 48, [&](const Vec3& dir, const Vec3& eye) {
        double t0, t1;
        if (homogeneous) return 3 * (clip(eye, dir, t0, t1) ? std::exp(-sigma * (t1 - t0)) : 1.0);
        return 3 * (1 - integrate(tf, eye, dir, fieldAt, scale, kSteps).alpha);
      });
      INFO((homogeneous ? "box" : "ramp") << ", density scale " << scale << ": " << a.mean << " against "
                                          << a.expected << " +- " << a.standardError);
      CHECK(a.within(4));
      CHECK(a.standardError < 0.01 * a.expected);
    }
}

TEST_CASE("a pixel's opacity is the share of its paths that met the medium", "[render][path]") {
  // A black medium before a white background: a path brings back white exactly when it escapes,
  // so the opacity is one minus the red channel; the escapes are checked against exp(-sigma d) above.
  const Volume v = rampAlongX();
  TransferFunction tf = ramp(0, kSide - 1, 0.08);
  tf.color = flat(0, 0).color;
  Scene s = dark(v, tf);
  s.render.background = {1, 1, 1};
  const Image image = render(v, s, 8);
  int partial = 0, clear = 0;
  for (size_t i = 0; i < image.alpha.size(); ++i) {
    CHECK(image.alpha[i] == Approx(1 - image.rgb[3 * i]).margin(1e-6));
    partial += image.alpha[i] > 0 && image.alpha[i] < 1;
    clear += image.alpha[i] == 0;
  }
  CHECK(partial > 50);
  CHECK(clear > 50);
}

TEST_CASE("delta tracking skips the empty regions between two slabs, and only them", "[render][path]") {
  // Two slabs of the ramp, at x < 2 and 16.5 < x < 19, seen along x, in regions 0 and 4 of the
  // six along x: from region 2, two from both, a walk skips regions 1 to 3, and must not skip 4.
  const Volume v = rampAlongX();
  TransferFunction tf;
  tf.opacity = {{0, 0.06}, {1, 0.06}, {2, 0}, {16.5, 0}, {17, 0.3}, {18.5, 0.3}, {19, 0}, {kSide - 1.0, 0}};
  tf.color = flat(0, 0).color;
  Scene s = dark(v, tf);
  s.render.background = {1, 1, 1};
  for (const Camera& camera : {Camera{{-40, 11.5, 13}, {11.5, 11.5, 11.5}, {0, 0, 1}, 40},
                               Camera{{60, -8, 30}, {11.5, 11.5, 11.5}, {0, 0, 1}, 40}}) {
    s.camera = camera;
    const Agreement a = agreement(v, s, 48, [&](const Vec3& dir, const Vec3& eye) {
      return 3 * (1 - integrate(tf, eye, dir, fieldAt, 1, kSteps).alpha);
    });
    INFO("eye " << camera.eye[0] << ": " << a.mean << " against " << a.expected << " +- " << a.standardError);
    CHECK(a.within(4));
    CHECK(a.standardError < 0.01 * a.expected);
  }
}

TEST_CASE("ratio tracking: single scattering of the sun in a homogeneous cube", "[render][path]") {
  const Volume v = rampAlongX();
  const double alpha = 0.06, sigma = -std::log(1 - alpha);  // per voxel; world = index here
  for (double g : {0.0, 0.6, -0.4}) {
    TransferFunction tf = flat(alpha, 1);
    tf.g = g;
    Scene s = dark(v, tf);
    s.render.path.sun = {1, 1, 1};
    s.render.path.sunRadiusDegrees = 0;
    s.render.light.direction = {0.4, 1, -0.7};  // the light travels along it
    const Vec3 towardsSun = normalized({-0.4, -1, 0.7});
    const Agreement a = agreement(v, s, 48, [&](const Vec3& dir, const Vec3& eye) {
      // The integral over the ray of T(eye, x) sigma p(g, dir . towardsSun) E T(x, sun), midpoints.
      double t0, t1;
      if (!clip(eye, dir, t0, t1)) return 0.0;
      const int n = 400;
      const double dt = (t1 - t0) / n, phase = path::henyeyGreenstein(g, dot(dir, towardsSun));
      double sum = 0;
      for (int i = 0; i < n; ++i) {
        const double t = t0 + (i + 0.5) * dt;
        const Vec3 x{eye[0] + t * dir[0], eye[1] + t * dir[1], eye[2] + t * dir[2]};
        sum += std::exp(-sigma * (t - t0)) * sigma * phase * std::exp(-sigma * exitDistance(x, towardsSun)) * dt;
      }
      return 3 * sum;
    });
    INFO("g " << g << ": " << a.mean << " against " << a.expected << " +- " << a.standardError);
    CHECK(a.within(4));
    CHECK(a.standardError < 0.02 * a.expected);
  }
}

TEST_CASE("the white furnace: albedo 1 under a uniform sky gives the sky everywhere", "[render][path]") {
  const Volume v = rampAlongX();
  for (double scale : {0.1, 1.0, 6.0})
    for (double g : {0.0, 0.8, -0.6}) {
      TransferFunction tf = flat(0.05, 1);  // optical depth across the cube about 1.2 * scale
      tf.g = g;
      Scene s = dark(v, tf);
      s.render.path.densityScale = scale;
      s.render.path.skyTop = s.render.path.skyBottom = {0.5, 0.5, 0.5};
      s.render.path.skyVisible = true;
      s.render.path.maxBounces = 1024;
      const Segmented seg = segment(v, s);
      Renderer r(v, seg.segmentation, s);
      const PassStats stats = r.renderPass();
      CHECK(double(stats.samples) > 100 * scale);  // tentative collisions: the furnace is not empty
      const Image image = r.image();
      float worst = 0;
      for (float c : image.rgb) worst = std::max(worst, std::abs(c - 0.5f));
      INFO("density scale " << scale << ", g " << g << ": largest difference " << worst);
      CHECK(worst < 1e-4f);
    }
}

TEST_CASE("an infinite medium: emission e and albedo c give e c (1 - c^(B+1)) / (1 - c)", "[render][path]") {
  const Volume v = rampAlongX();
  const double grey = 0.6, c = srgbToLinear(float(grey)), e = 0.5;
  for (int bounces : {0, 3, 20}) {
    TransferFunction tf = flat(0.9, grey);
    tf.emission = e;
    Scene s = dark(v, tf);
    s.render.path.densityScale = 100;  // over 2000 optical depths to the faces: nothing escapes
    s.render.path.maxBounces = bounces;
    s.camera = Camera{{11.5, 11.5, 11.5}, {11.5, 20, 13}, {0, 0, 1}, 60};  // inside
    const double expected = 3 * e * c * (1 - std::pow(c, bounces + 1)) / (1 - c);
    const Agreement a = agreement(v, s, 256, [&](const Vec3&, const Vec3&) { return expected; });
    INFO(bounces << " bounces: " << a.mean << " against " << a.expected << " +- " << a.standardError);
    CHECK(a.within(4));
    CHECK(std::abs(a.mean - expected) < 0.01 * expected);
  }
}

TEST_CASE("emission alone is the emission-absorption integral, as the marcher draws it", "[render][path]") {
  const Volume v = rampAlongX();
  TransferFunction tf = ramp(0, kSide - 1, 0.08);  // viridis
  tf.emission = 1;
  Scene s = dark(v, tf);
  const Agreement a = agreement(v, s, 64, [&](const Vec3& dir, const Vec3& eye) {
    const auto rgb = integrate(tf, eye, dir, fieldAt, 1, kSteps).rgb;
    return rgb[0] + rgb[1] + rgb[2];
  });
  INFO(a.mean << " against " << a.expected << " +- " << a.standardError);
  CHECK(a.within(4));
  CHECK(a.standardError < 0.01 * a.expected);

  // Pixel by pixel against the marcher at a fine step: the difference is the paths' noise.
  Scene marched = s;
  marched.render.mode = RenderSettings::Mode::March;
  marched.render.step = 0.125;
  const Image traced = render(v, s, 256), reference = render(v, marched, 8);
  double sum = 0;
  for (size_t i = 0; i < traced.rgb.size(); ++i) sum += std::abs(traced.rgb[i] - reference.rgb[i]);
  const double meanDifference = sum / double(traced.rgb.size());
  INFO("mean difference from the marcher after 256 passes: " << meanDifference);
  CHECK(meanDifference < 0.01);
}

TEST_CASE("path-traced passes are the same bits on 1, 2 and 3 threads", "[render][path]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.render.mode = RenderSettings::Mode::Path;
  const Segmented seg = segment(v, s);
  const uint32_t peak = peakSegment(seg.segmentation);
  SegmentGroup forward{"forward", {peak}, s.defaultTransferFunction};
  forward.transferFunction.g = 0.7;
  forward.transferFunction.emission = 0.2;
  s.groups = {forward};
  s.render.path.skyVisible = true;
  for (auto rule : {RenderSettings::Boundary::Exact, RenderSettings::Boundary::Voxel}) {
    s.render.boundary = rule;
    const Image one = render(v, s, 3, 1);
    CHECK(litPixels(one) > 100);
    CHECK(allFinite(one));
    CHECK(render(v, s, 3, 2).rgb == one.rgb);
    CHECK(render(v, s, 3, 3).rgb == one.rgb);
  }
}

TEST_CASE("path tracing at the extremes gives finite images and ends", "[render][path]") {
  const Volume v = rampAlongX();
  for (double opacity : {1.0, 0.3})
    for (double scale : {1e-6, 1.0, 1e6})
      for (double grey : {0.0, 1.0})
        for (double g : {-0.99, 0.99}) {
          TransferFunction tf = flat(opacity, grey);
          tf.g = g;
          tf.emission = 1;
          Scene s = dark(v, tf);
          s.render.width = s.render.height = 6;
          s.render.path = PathSettings{};  // the default sun and sky
          s.render.path.densityScale = scale;
          s.render.path.maxBounces = 64;
          for (bool inside : {false, true}) {
            if (inside) s.camera = Camera{{11.5, 11.5, 11.5}, {11.5, 20, 13}, {0, 0, 1}, 60};
            INFO("opacity " << opacity << ", density scale " << scale << ", grey " << grey << ", g " << g
                            << (inside ? ", inside" : ""));
            CHECK(allFinite(render(v, s, 2)));
          }
        }
}

TEST_CASE("a path stops at its collision cap, and the pass counts it", "[render][path]") {
  // A spike in each leaf gives every leaf a majorant of opacity 1 at a density scale of 1e6, while
  // the rays between the spikes meet nearly nothing: about 1e7 null collisions per voxel.
  const Volume v = floatVolume({16, 16, 16}, [](int x, int y, int z) { return x % 8 == 3 && y % 8 == 3 && z % 8 == 3; });
  Scene s = sceneFor(v);
  s.defaultTransferFunction.opacity = {{0, 0}, {1, 1}};
  s.render.mode = RenderSettings::Mode::Path;
  s.render.path.densityScale = 1e6;
  s.render.width = s.render.height = 3;
  s.camera = Camera{{7.5, -30, 7.6}, {7.5, 7.5, 7.6}, {0, 0, 1}, 10};
  const Segmented seg = segment(v, s);
  Renderer r(v, seg.segmentation, s);
  const PassStats stats = r.renderPass();
  CHECK(stats.capped > 0);
  CHECK(stats.samples >= stats.capped * kMostCollisions);
  CHECK(allFinite(r.image()));
}

TEST_CASE("hiding a segment changes only the pixels whose paths meet its leaves", "[render][path]") {
  // Emission alone and no light: a path is its eye ray up to its first collision. Hiding a segment
  // changes the medium only in the leaves whose voxels (or, with exact boundaries, whose voxels'
  // neighbours) are its; an eye ray that crosses none of them gives the same bits.
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.render.mode = RenderSettings::Mode::Path;
  s.render.path.sun = {0, 0, 0};
  s.render.path.skyTop = s.render.path.skyBottom = {0, 0, 0};
  s.render.path.maxBounces = 0;
  s.defaultTransferFunction.emission = 1;
  s.render.width = s.render.height = 48;
  const Segmented seg = segment(v, s);
  const uint32_t peak = peakSegment(seg.segmentation);
  std::vector<Box3> leaves;  // the leaf regions of the peak's voxels and their neighbours, a voxel wider
  std::vector<char> marked;
  const std::array<int64_t, 3> n{(v.dims[0] + 7) / 8, (v.dims[1] + 7) / 8, (v.dims[2] + 7) / 8};
  marked.assign(size_t(n[0] * n[1] * n[2]), 0);
  for (int64_t z = 0; z < v.dims[2]; ++z)
    for (int64_t y = 0; y < v.dims[1]; ++y)
      for (int64_t x = 0; x < v.dims[0]; ++x) {
        if (seg.segmentation.voxelSegment[size_t(x + v.dims[0] * (y + v.dims[1] * z))] != int32_t(peak)) continue;
        for (int64_t dz = -1; dz <= 1; ++dz)
          for (int64_t dy = -1; dy <= 1; ++dy)
            for (int64_t dx = -1; dx <= 1; ++dx) {
              const std::array<int64_t, 3> c{std::clamp(x + dx, int64_t{0}, v.dims[0] - 1) / 8,
                                             std::clamp(y + dy, int64_t{0}, v.dims[1] - 1) / 8,
                                             std::clamp(z + dz, int64_t{0}, v.dims[2] - 1) / 8};
              marked[size_t(c[0] + n[0] * (c[1] + n[1] * c[2]))] = 1;
            }
      }
  for (int64_t c = 0; c < int64_t(marked.size()); ++c)
    if (marked[size_t(c)]) {
      const std::array<int64_t, 3> at{c % n[0], c / n[0] % n[1], c / (n[0] * n[1])};
      Box3 box;
      box.extend({float(8 * at[0]) - 1.5f, float(8 * at[1]) - 1.5f, float(8 * at[2]) - 1.5f},
                 {float(8 * at[0]) + 8.5f, float(8 * at[1]) + 8.5f, float(8 * at[2]) + 8.5f});
      leaves.push_back(box);
    }
  auto crosses = [&](const Vec3& eye, const Vec3& dir) {
    for (const Box3& b : leaves) {
      double t0 = 0, t1 = INFINITY;
      for (int a = 0; a < 3; ++a) {
        double ta = (b.lo[a] - eye[a]) / dir[a], tb = (b.hi[a] - eye[a]) / dir[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta), t1 = std::min(t1, tb);
      }
      if (t0 <= t1) return true;
    }
    return false;
  };
  const int passes = 3;
  for (auto rule : {RenderSettings::Boundary::Exact, RenderSettings::Boundary::Voxel}) {
    s.render.boundary = rule;
    Scene hidden = s;
    hidden.hidden = {peak};
    const Image all = render(v, s, passes), without = render(v, hidden, passes);
    const Segmented same = segment(v, s);
    Renderer r(v, same.segmentation, s);
    const PinholeCamera camera(r.camera(), s.render.width, s.render.height);
    int untouched = 0, changed = 0;
    for (int y = 0; y < s.render.height; ++y)
      for (int x = 0; x < s.render.width; ++x) {
        bool meets = false;
        for (int p = 1; p <= passes; ++p) meets |= crosses(camera.eye(), pixelRay(camera, s.render.width, x, y, p).direction);
        const size_t i = 3 * size_t(y * s.render.width + x);
        const bool same_bits = std::equal(&all.rgb[i], &all.rgb[i] + 3, &without.rgb[i]);
        if (!meets) {
          ++untouched;
          CHECK(same_bits);
        }
        changed += !same_bits;
      }
    INFO((rule == RenderSettings::Boundary::Exact ? "exact" : "voxel") << ": " << untouched << " pixels miss the leaves, "
                                                                        << changed << " changed");
    CHECK(untouched > 200);
    CHECK(changed > 20);
  }
}

TEST_CASE("a path-traced scene set on a renderer draws what a new renderer draws", "[render][path]") {
  // The medium is kept across camera and light moves and remade when the segments' tables change.
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.render.mode = RenderSettings::Mode::Path;
  const Segmented seg = segment(v, s);
  Renderer r(v, seg.segmentation, s, RendererOptions{true});
  Scene moved = s;
  moved.camera = Camera{{-30, 10, 40}, {12, 10, 9}, {0, 0, 1}, 35};
  moved.render.light.direction = {1, -0.5, -1};
  Scene hidden = moved;
  hidden.hidden = {peakSegment(seg.segmentation)};
  for (const Scene* next : {&moved, &hidden}) {
    r.setScene(*next);
    r.renderPass();
    Renderer fresh(v, seg.segmentation, *next, RendererOptions{true});
    fresh.renderPass();
    CHECK(r.image().rgb == fresh.image().rgb);
  }
}
