// Picking: the segment a click on a pixel selects is the first along its ray to add opacity, as
// an independent fine march over the volume's trilinear interpolant finds it; hidden segments are
// seen through; the background and points off the image pick nothing.
#include <catch2/catch.hpp>

#include <algorithm>
#include <optional>
#include <set>

#include "render/renderer.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

namespace {

// The volume's trilinear interpolant at index-space point p (clamped to the voxel centres).
double trilinearAt(const Volume& v, const Vec3& p) {
  std::array<int64_t, 3> i0;
  std::array<double, 3> u;
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(p[a], 0.0, double(v.dims[a] - 1));
    i0[a] = std::min<int64_t>(int64_t(c), v.dims[a] - 2);
    u[a] = c - double(i0[a]);
  }
  double sum = 0;
  for (int k = 0; k < 8; ++k) {
    double w = 1;
    int64_t index = 0, stride = 1;
    for (int a = 0; a < 3; ++a) {
      const int bit = (k >> a) & 1;
      w *= bit ? u[a] : 1 - u[a];
      index += (i0[a] + bit) * stride;
      stride *= v.dims[a];
    }
    sum += w * v.valueAt(index);
  }
  return sum;
}

// Along a pixel's ray, every `step` / 100 world units: the first point above `threshold` (where the
// ramp's opacity starts) and the highest value met.
struct Reference {
  std::optional<double> hit;  // distance from the eye
  double above = 0;            // the length of the ray's first stretch above the threshold
  double highest = -1e300;
};
Reference fineMarch(const Volume& v, const Vec3& eye, const Vec3& dir, double threshold, double step) {
  Reference out;
  bool inFirst = false;  // in the first stretch above the threshold
  const double far = 4.0 * double(v.dims[0] + v.dims[1] + v.dims[2]) + length(eye);
  for (double t = 0; t < far; t += step / 100) {
    const Vec3 p{eye[0] + t * dir[0], eye[1] + t * dir[1], eye[2] + t * dir[2]};
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside &= p[a] >= -0.5 && p[a] <= double(v.dims[a]) - 0.5;
    if (!inside) continue;
    const double f = trilinearAt(v, p);
    out.highest = std::max(out.highest, f);
    if (f > threshold && !out.hit) out.hit = t, inFirst = true;
    inFirst &= f > threshold;
    if (inFirst) out.above = t + step / 100 - *out.hit;
  }
  return out;
}

// The segments of the voxels nearest to the ray's points from distance t0 on, over one step: one
// segment means any sample the marcher takes there belongs to it.
std::set<uint32_t> segmentsNear(const Volume& v, const Segmentation& seg, const Vec3& eye, const Vec3& dir, double t0,
                                double step) {
  std::set<uint32_t> out;
  for (double t = t0 - 0.05; t <= t0 + step + 0.05; t += step / 50) {
    int64_t index = 0, stride = 1;
    for (int a = 0; a < 3; ++a) {
      const double p = std::clamp(eye[a] + t * dir[a], 0.0, double(v.dims[a] - 1));
      index += int64_t(std::lround(p)) * stride;
      stride *= v.dims[a];
    }
    out.insert(seg.voxelSegment[index]);
  }
  return out;
}

// The bumps' cores only: opacity from halfway between the saddle joining them (the highest value
// of the rest) and the lower peak.
Scene coresScene(const Volume& v, RenderSettings::Boundary boundary) {
  Scene s = segmentedScene(v);
  const Segmented seg = segment(v, s);
  REQUIRE(seg.segmentation.segments.size() == 3);
  std::vector<double> highest(3, -1e300);
  for (int64_t i = 0; i < v.voxelCount(); ++i) {
    double& h = highest[seg.segmentation.voxelSegment[i]];
    h = std::max(h, v.valueAt(i));
  }
  std::sort(highest.begin(), highest.end());  // the rest's, the lower peak, the higher peak
  s.defaultTransferFunction = ramp(0.5 * (highest[0] + highest[1]), highest[2], 0.5);
  s.render.boundary = boundary;
  return s;
}

}  // namespace

TEST_CASE("a click picks the segment the first opaque point along its pixel's ray lies in", "[render][pick]") {
  const Volume v = twoBumps();
  for (const auto boundary : {RenderSettings::Boundary::Voxel, RenderSettings::Boundary::Exact}) {
    Scene s = coresScene(v, boundary);
    s.render.width = 100;
    s.render.height = 80;
    const Segmented seg = segment(v, s);
    const Renderer r(v, seg.segmentation, s);
    const PinholeCamera camera(r.camera(), s.render.width, s.render.height);
    const double threshold = s.defaultTransferFunction.opacity.front().value;
    int compared = 0, background = 0;
    std::set<uint32_t> picked;
    for (int y = 0; y < s.render.height; ++y)
      for (int x = 0; x < s.render.width; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const Vec3 dir = camera.direction(px, py);
        const Reference ref = fineMarch(v, camera.eye(), dir, threshold, s.render.step);
        const std::optional<uint32_t> pick = r.pick(px, py);
        if (!ref.hit) {
          // A ray that never comes near the threshold adds no opacity; one grazing it may.
          if (ref.highest < threshold - 1e-3) {
            CHECK_FALSE(pick);
            ++background;
          }
          continue;
        }
        // A stretch shorter than a step may fall between samples: then either is right. So is either
        // segment where the marcher's first sample past the crossing may lie in another.
        if (ref.above < 1.01 * s.render.step) continue;
        const std::set<uint32_t> near = segmentsNear(v, seg.segmentation, camera.eye(), dir, *ref.hit, s.render.step);
        REQUIRE(pick);
        if (near.size() > 1) continue;
        CHECK(*pick == *near.begin());
        picked.insert(*pick);
        ++compared;
      }
    INFO("boundary rule " << int(boundary));
    CHECK(compared > 100);
    CHECK(background > 4000);
    CHECK(picked.size() == 2);  // both bumps
  }
}

TEST_CASE("a hidden segment is seen through, and off the image or past everything, nothing is picked",
          "[render][pick]") {
  const Volume v = twoBumps();
  for (const auto boundary : {RenderSettings::Boundary::Voxel, RenderSettings::Boundary::Exact}) {
    Scene s = coresScene(v, boundary);
    // Looking along -x through both bumps' centres (x = 16 in front of x = 7).
    s.camera = Camera{{80, 9.5, 8.5}, {0, 9.5, 8.5}, {0, 0, 1}, 20};
    const Segmented seg = segment(v, s);
    const auto segmentAt = [&](int x, int y, int z) {
      return seg.segmentation.voxelSegment[x + int64_t(v.dims[0]) * (y + int64_t(v.dims[1]) * z)];
    };
    const uint32_t front = segmentAt(16, 10, 8), back = segmentAt(7, 9, 9);
    REQUIRE(front != back);
    RendererOptions all;
    all.allSegments = true;
    Renderer r(v, seg.segmentation, s, all);
    const double cx = s.render.width / 2.0, cy = s.render.height / 2.0;
    CHECK(r.pick(cx, cy) == front);
    Scene hidden = s;
    hidden.hidden = {front};
    r.setScene(hidden);
    CHECK(r.pick(cx, cy) == back);
    hidden.hidden = {front, back};
    r.setScene(hidden);
    CHECK_FALSE(r.pick(cx, cy));
    r.setScene(s);
    CHECK_FALSE(r.pick(0.5, 0.5));  // a corner: past the volume
    CHECK_FALSE(r.pick(-1, cy));
    CHECK_FALSE(r.pick(cx, s.render.height + 1.0));
    CHECK_FALSE(r.pick(std::nan(""), cy));
  }
}
