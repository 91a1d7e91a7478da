// Exact boundaries where two branches above one saddle meet inside a voxel face or cell (issue
// 17): two bumps whose superlevel sets join at a face saddle (in each orientation, mirrored, on
// 8-bit data) or a body saddle of the trilinear interpolant. The reference is written here, apart
// from the rule: a point above the saddle belongs to the bump that gradient ascent on the
// interpolant reaches from it, so (1) each sample's segment from the rule is checked against it,
// and (2) a close-up of the saddle in profile, with one bump's segment drawn at a constant opacity
// per voxel, is checked against the length each pixel's ray spends in that bump, which the image
// gives back exactly (1 - v = (1 - alpha)^length).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "render/grids/segment_volume.h"
#include "render/pixel_ray.h"
#include "render/renderer.h"
#include "render/segment_rule.h"
#include "tests/support/test_volumes.h"
#include "topology/interpolant_saddles.h"
#include "topology/segment_hierarchy.h"
#include "topology/topology.h"

using namespace topovol;
using topovol::test::floatVolume;
using topovol::test::gaussian;

namespace {

using P3 = std::array<double, 3>;

// The volume's trilinear interpolant at index-space point p (clamped to the voxel centres) and its
// gradient, from the values alone.
struct Interpolant {
  const Volume& volume;
  double voxel(int64_t x, int64_t y, int64_t z) const {
    const int64_t i = x + volume.dims[0] * (y + volume.dims[1] * z);
    return volume.type == ScalarType::UInt8 ? double(volume.data<uint8_t>()[i]) : double(volume.data<float>()[i]);
  }
  double at(const P3& p, P3* gradient = nullptr) const {
    std::array<int64_t, 3> i;
    P3 u;
    for (int a = 0; a < 3; ++a) {
      const double c = std::clamp(p[a], 0.0, double(volume.dims[a] - 1));
      i[a] = std::min<int64_t>(int64_t(c), volume.dims[a] - 2);
      u[a] = c - double(i[a]);
    }
    double f = 0;
    P3 g{0, 0, 0};
    for (int k = 0; k < 8; ++k) {
      const int b[3] = {k & 1, (k >> 1) & 1, k >> 2};
      const double v = voxel(i[0] + b[0], i[1] + b[1], i[2] + b[2]);
      double w[3];
      for (int a = 0; a < 3; ++a) w[a] = b[a] ? u[a] : 1 - u[a];
      f += v * w[0] * w[1] * w[2];
      for (int a = 0; a < 3; ++a) g[a] += v * (b[a] ? 1 : -1) * w[(a + 1) % 3] * w[(a + 2) % 3];
    }
    if (gradient) *gradient = g;
    return f;
  }
};

double distance(const P3& a, const P3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Two bumps, the segmentation of their trilinear mesh's contour tree at 2 %, the segments of the
// two peaks (red the higher) and the saddle where they meet.
struct Bumps {
  std::string name;
  Volume volume;
  P3 redPeak, bluePeak;  // the voxels of the two maxima
  Segmentation segmentation;
  SegmentHierarchy hierarchy;
  uint32_t red = 0, blue = 0;
  double saddle = 0;  // the value where red and blue meet
  InterpolantSaddle where;

  Bumps(std::string n, Volume v, const P3& redVoxel, const P3& blueVoxel)
      : name(std::move(n)), volume(std::move(v)), redPeak(redVoxel), bluePeak(blueVoxel) {
    const Topology topology = computeTopology(volume, TreeType::Contour, MeshConvention::Trilinear);
    segmentation = segmentAtThreshold(topology.tree, topology.pruning, absoluteThreshold(topology, 0.02), true);
    hierarchy = segmentHierarchy(segmentation);
    red = segmentOf(redPeak), blue = segmentOf(bluePeak);
    saddle = sharedNodeValue(hierarchy, red, blue);
    const std::vector<InterpolantSaddle> saddles = findInterpolantSaddles(volume);
    double nearest = INFINITY;
    for (const InterpolantSaddle& s : saddles)
      if (std::abs(s.value - saddle) < nearest) nearest = std::abs(s.value - saddle), where = s;
  }
  uint32_t segmentOf(const P3& voxel) const {
    return segmentation.voxelSegment[size_t(voxel[0] + volume.dims[0] * (voxel[1] + volume.dims[1] * voxel[2]))];
  }
  P3 saddlePoint() const { return saddlePosition(volume, where); }

  // The reference: the segment of the peak that gradient ascent from p reaches (p above the
  // saddle), with steps short enough never to leave p's component of {f > saddle}; kNoSegment if
  // it reaches neither.
  uint32_t ascent(P3 p) const {
    const Interpolant field{volume};
    for (int i = 0; i < 200000; ++i) {
      if (distance(p, redPeak) < 0.75) return red;
      if (distance(p, bluePeak) < 0.75) return blue;
      P3 g;
      const double f = field.at(p, &g), norm = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
      if (!(norm > 0)) return kNoSegment;
      const double step = std::clamp(0.25 * (f - saddle) / norm, 1e-5, 0.05);
      for (int a = 0; a < 3; ++a) p[a] += step * g[a] / norm;
    }
    return kNoSegment;
  }
};

// The voxel of highest value among the 27 around c.
P3 highestVoxelNear(const Volume& v, const P3& c) {
  const Interpolant f{v};
  P3 best{std::round(c[0]), std::round(c[1]), std::round(c[2])};
  for (int k = 0; k < 27; ++k) {
    const P3 at{std::round(c[0]) + k % 3 - 1, std::round(c[1]) + (k / 3) % 3 - 1, std::round(c[2]) + k / 9 - 1};
    if (f.at(at) > f.at(best)) best = at;
  }
  return best;
}

// The face case of the issue: centres (0.33, 0.37, 0.42) and (0.67, 0.63, 0.59) of a 40^3 grid,
// widths 0.125 and 0.10 of it, heights 1 and 0.8; its axes permuted (axis a of the field is axis
// order[a] of the grid) and optionally mirrored in x, optionally stored as 8-bit.
Bumps faceCase(std::string name, std::array<int, 3> order, bool mirror, bool bytes) {
  const double n = 39;
  const P3 c1{0.33 * n, 0.37 * n, 0.42 * n}, c2{0.67 * n, 0.63 * n, 0.59 * n};
  auto place = [&](const P3& c) {
    P3 out;
    for (int a = 0; a < 3; ++a) out[order[a]] = c[a];
    if (mirror) out[0] = n - out[0];
    return out;
  };
  const P3 a = place(c1), b = place(c2);
  Volume v = floatVolume({40, 40, 40}, [&](int x, int y, int z) {
    return gaussian(x, y, z, a[0], a[1], a[2], 0.125 * n) + 0.8 * gaussian(x, y, z, b[0], b[1], b[2], 0.10 * n);
  });
  if (bytes) {
    Volume q = makeVolume(v.dims, ScalarType::UInt8, "8-bit bumps");
    for (int64_t i = 0; i < v.voxelCount(); ++i) q.data<uint8_t>()[i] = uint8_t(std::lround(v.data<float>()[i] * 255));
    v = std::move(q);
  }
  const P3 redPeak = highestVoxelNear(v, a), bluePeak = highestVoxelNear(v, b);
  return Bumps(std::move(name), std::move(v), redPeak, bluePeak);
}

// Two peaks at opposite corners of one cell, every other voxel of that cell low: their superlevel
// sets first meet at the cell's body saddle.
Bumps bodyCase() {
  const P3 a{9, 9, 9}, b{10, 10, 10};
  Volume v = floatVolume({20, 20, 20}, [&](int x, int y, int z) {
    const int lo = std::max({x, y, z}), hi = std::min({x, y, z});
    if (lo <= 9) return gaussian(x, y, z, a[0], a[1], a[2], 3);
    if (hi >= 10) return 0.8 * gaussian(x, y, z, b[0], b[1], b[2], 3);
    return 0.05 + 0.001 * (x + 2 * y + 3 * z) / 60.0;
  });
  return Bumps("body", std::move(v), a, b);
}

// What the renderer's rule needs, built as the renderer builds it, every segment shown.
struct RuleData {
  BrickPool pool;
  std::vector<uint64_t> uniform;
  explicit RuleData(const Bumps& b) {
    const SegmentVolume grids(b.volume, b.segmentation, std::vector<char>(b.segmentation.segments.size(), 1), 1, true);
    pool = grids.bricks(b.volume);
    addCornerLabels(pool, b.segmentation.voxelSegment);
    std::vector<uint32_t> identity(b.segmentation.segments.size());
    for (uint32_t s = 0; s < identity.size(); ++s) identity[s] = s;
    uniform = uniformCornerCells(pool, b.hierarchy, identity).bits;
  }
  // The rule afresh, or with the cache the marcher keeps from sample to sample.
  uint32_t segment(const Bumps& b, const P3& p, double f, CellRule* cache = nullptr) const {
    const int32_t leaf = leafOf(pool, nearestVoxel(pool, p));
    REQUIRE(leaf >= 0);
    const auto& o = pool.leaves[leaf].origin;
    const std::array<float, 3> q{float(p[0] - (o[0] - pool.border)), float(p[1] - (o[1] - pool.border)),
                                 float(p[2] - (o[2] - pool.border))};
    CellRule fresh;
    CellRule& rule = cache ? *cache : fresh;
    if (!pool.bytes8.empty())
      return exactSegment(pool, b.hierarchy, uniform.data(), uint32_t(leaf),
                          pool.bytes8.data() + leaf * pool.blockSize(), q, float(f), rule);
    return exactSegment(pool, b.hierarchy, uniform.data(), uint32_t(leaf),
                        pool.values.data() + leaf * pool.blockSize(), q, float(f), rule);
  }
};

std::vector<Bumps> cases() {
  std::vector<Bumps> out;
  out.push_back(faceCase("face xyz", {0, 1, 2}, false, false));
  out.push_back(faceCase("face yzx", {1, 2, 0}, false, false));
  out.push_back(faceCase("face zxy", {2, 0, 1}, false, false));
  out.push_back(faceCase("face mirrored", {0, 1, 2}, true, false));
  out.push_back(faceCase("face 8-bit", {0, 1, 2}, false, true));
  out.push_back(bodyCase());
  return out;
}

}  // namespace

TEST_CASE("the cases put the two peaks' meeting in a face of each orientation and in a body", "[render][saddle]") {
  std::vector<SaddleKind> kinds;
  for (const Bumps& b : cases()) {
    INFO(b.name);
    REQUIRE(b.red != b.blue);
    REQUIRE(std::isfinite(b.saddle));  // siblings at one node
    std::printf("saddle: %-13s %zu segments, saddle %.6f (kind %d at %.2f %.2f %.2f)\n", b.name.c_str(),
                b.segmentation.segments.size(), b.saddle, int(b.where.kind), b.saddlePoint()[0], b.saddlePoint()[1],
                b.saddlePoint()[2]);
    CHECK(std::abs(b.where.value - b.saddle) <= 1e-6 * std::max(1.0, b.saddle));
    kinds.push_back(b.where.kind);
  }
  for (SaddleKind k : {SaddleKind::FaceX, SaddleKind::FaceY, SaddleKind::FaceZ})
    CHECK(std::count(kinds.begin(), kinds.end(), k) >= 1);
  CHECK(kinds.back() >= SaddleKind::BodyPlus);
}

TEST_CASE("beside a face or body saddle each sample takes the bump gradient ascent reaches", "[render][saddle]") {
  for (const Bumps& b : cases()) {
    INFO(b.name);
    const RuleData rule(b);
    const Interpolant field{b.volume};
    const P3 s = b.saddlePoint();
    int64_t above = 0, wrong = 0, undecided = 0, belowWrong = 0, cacheDiffers = 0;
    CellRule cache;  // carried from point to point, as along a ray: eight points a cell along x
    // Points every 1/8 voxel (off the grid's planes) within 2 voxels of the saddle.
    for (int k = 0; k < 32 * 32 * 32; ++k) {
      const P3 p{s[0] - 2 + (k % 32 + 0.43) / 8, s[1] - 2 + ((k / 32) % 32 + 0.29) / 8, s[2] - 2 + (k / 1024 + 0.37) / 8};
      const double f = field.at(p);
      const uint32_t got = rule.segment(b, p, f);
      cacheDiffers += rule.segment(b, p, f, &cache) != got;
      if (f < b.saddle) {  // below the saddle: neither bump
        belowWrong += got == b.red || got == b.blue;
        continue;
      }
      const uint32_t truth = b.ascent(p);
      if (truth == kNoSegment) {
        ++undecided;
        continue;
      }
      ++above;
      wrong += got != truth;
    }
    std::printf("saddle: %-13s %lld samples above the saddle, %lld in the wrong bump, %lld undecided; %lld below "
                "in a bump\n",
                b.name.c_str(), (long long)above, (long long)wrong, (long long)undecided, (long long)belowWrong);
    CHECK(cacheDiffers == 0);
    CHECK(above > 1000);
    CHECK(undecided <= above / 1000);
    CHECK(wrong <= above / 2000);
    CHECK(belowWrong <= above / 2000);
  }
}

namespace {

// The close-up in profile: a 32^2 view 4.4 voxels high of the saddle, the peaks' axis upright.
Scene closeUp(const Bumps& b, double step) {
  const P3 s = b.saddlePoint();
  P3 axis, side;
  for (int a = 0; a < 3; ++a) axis[a] = b.bluePeak[a] - b.redPeak[a];
  side = {axis[1], -axis[0], 0};  // axis x z
  if (std::hypot(side[0], side[1]) < 1e-9) side = {1, 0, 0};
  const double n = std::sqrt(side[0] * side[0] + side[1] * side[1] + side[2] * side[2]);
  Scene scene;
  scene.file = b.name;
  Camera camera;
  camera.target = s;
  for (int a = 0; a < 3; ++a) camera.eye[a] = s[a] + 25 * side[a] / n;
  camera.up = axis;
  camera.fovDegrees = 10;
  scene.camera = camera;
  const double lo = b.saddle - 10, hi = b.saddle + 300;
  TransferFunction clear, red;
  clear.opacity = {{lo, 0}};
  red.opacity = {{lo, 0.1}};
  clear.color = red.color = {{lo, {1, 1, 1}}, {hi, {1, 1, 1}}};
  scene.defaultTransferFunction = clear;
  scene.groups.push_back({"red", {b.red}, red});
  scene.render.width = scene.render.height = 32;
  scene.render.step = step;
  scene.render.boundary = RenderSettings::Boundary::Exact;
  return scene;
}

// The length (voxels) of the ray from `eye` along `dir` inside the red bump's segment: samples
// every 1/64 voxel; a run of samples above the saddle is one component of {f > saddle}, whose
// bump one ascent tells.
double redLength(const Bumps& b, const P3& eye, const P3& dir) {
  const Interpolant field{b.volume};
  constexpr double dt = 1.0 / 64;
  double length = 0, run = 0, best = -INFINITY;
  P3 top{};
  auto endRun = [&] {
    if (run > 0 && b.ascent(top) == b.red) length += run;
    run = 0, best = -INFINITY;
  };
  for (double t = 0.5 * dt; t < 60; t += dt) {
    const P3 p{eye[0] + t * dir[0], eye[1] + t * dir[1], eye[2] + t * dir[2]};
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside &= p[a] >= -0.5 && p[a] <= b.volume.dims[a] - 0.5;
    const double f = inside ? field.at(p) : -INFINITY;
    if (!(f > b.saddle)) {
      endRun();
      continue;
    }
    run += dt;
    if (f > best) best = f, top = p;
  }
  endRun();
  return length;
}

}  // namespace

TEST_CASE("the close-up of a face or body saddle converges with the step", "[render][saddle]") {
  std::vector<Bumps> all = cases();
  for (const Bumps* b : {&all[0], &all[5]}) {
    INFO(b->name);
    std::vector<double> errors;
    std::vector<double> truth;
    for (double step : {1.0, 0.5, 0.25}) {
      const Scene scene = closeUp(*b, step);
      Renderer renderer(b->volume, b->segmentation, scene);
      renderer.renderPass();
      const Image image = renderer.image();
      const PinholeCamera camera(renderer.camera(), image.width, image.height);
      if (truth.empty())
        for (int y = 0; y < image.height; ++y)
          for (int x = 0; x < image.width; ++x)
            truth.push_back(redLength(*b, camera.eye(), pixelRay(camera, image.width, x, y, 1).direction));
      double sum = 0, lit = 0;
      for (int i = 0; i < image.width * image.height; ++i) {
        const double v = image.rgb[3 * size_t(i)], length = std::log1p(-v) / std::log1p(-0.1);
        sum += (length - truth[i]) * (length - truth[i]);
        lit += truth[i] > 0;
      }
      errors.push_back(std::sqrt(sum / double(truth.size())));
      std::printf("saddle: %-13s close-up step %.2f: RMS error %.5f voxels of red length (%g of %zu rays in red)\n",
                  b->name.c_str(), step, errors.back(), lit, truth.size());
      CHECK(lit > truth.size() / 10);  // the view does show the red bump
    }
    CHECK(errors[2] <= 0.6 * errors[0]);  // falls with the step
    CHECK(errors[2] <= 0.01);
  }
}
