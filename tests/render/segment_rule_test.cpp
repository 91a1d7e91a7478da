// Exact segment boundaries: on two Gaussian bumps the boundary between each peak's segment and the
// rest is the isosurface at their saddle's value. Rendered with the peaks opaque and the rest
// transparent, the exact rule draws the same silhouette as one transfer function stepping to
// opaque at the saddle value over the unsegmented volume; the voxel rule draws voxel faces.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "render/renderer.h"
#include "tests/support/test_volumes.h"
#include "topology/topology.h"

using namespace topovol;
using topovol::test::floatVolume;
using topovol::test::gaussian;

namespace {

Volume bumps() {
  return floatVolume({40, 30, 28}, [](int x, int y, int z) {
    return gaussian(x, y, z, 13, 15, 14, 6) + 0.8 * gaussian(x, y, z, 27, 16, 13, 5);
  });
}

TransferFunction flat(double lo, double hi, std::vector<OpacityPoint> opacity) {
  TransferFunction tf;
  tf.opacity = std::move(opacity);
  tf.color = {{lo, {1, 1, 1}}, {hi, {1, 1, 1}}};
  return tf;
}

struct Setup {
  Volume volume = bumps();
  Topology topology = computeTopology(volume, TreeType::Contour);
  Segmentation segmentation;
  double saddle = 0;
  std::vector<uint32_t> peaks;
  Setup() {
    segmentation = segmentAtThreshold(topology.tree, topology.pruning, absoluteThreshold(topology, 0.03), true);
    for (uint32_t s = 0; s < segmentation.segments.size(); ++s)
      if (segmentation.segments[s].upperType == NodeType::Maximum) {
        peaks.push_back(s);
        saddle = segmentation.segments[s].lowerValue;
      }
  }
  Scene scene(RenderSettings::Boundary rule, bool skipping) const {
    const auto& r = topology.valueRange;
    Scene s;
    s.file = "bumps";
    s.defaultTransferFunction = flat(r[0], r[1], {{r[0], 0}});
    s.groups.push_back({"peaks", peaks, flat(r[0], r[1], {{r[0], 1}})});
    s.render.width = 400;
    s.render.height = 300;
    s.render.step = 0.5;
    s.render.boundary = rule;
    s.render.skipping = skipping;
    return s;
  }
};

Image render(const Volume& v, const Segmentation& seg, const Scene& s, int threads = 2) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Image image;
  tbb::task_arena(threads).execute([&] {
    Renderer r(v, seg, s);
    r.renderPass();
    image = r.image();
  });
  return image;
}

int64_t differing(const Image& a, const Image& b) {
  int64_t n = 0;
  for (size_t i = 0; i < a.rgb.size(); i += 3) n += std::abs(a.rgb[i] - b.rgb[i]) > 0.1f;
  return n;
}

int64_t lit(const Image& a) {
  int64_t n = 0;
  for (size_t i = 0; i < a.rgb.size(); i += 3) n += a.rgb[i] > 0.5f;
  return n;
}

}  // namespace

TEST_CASE("exact boundaries follow the saddle isosurface, and voxel boundaries do not", "[render]") {
  const Setup s;
  REQUIRE(s.peaks.size() == 2);
  // The reference: no segments, opaque at and above the saddle value.
  Segmentation whole = segmentAtThreshold(s.topology.tree, s.topology.pruning, 1e300, true);
  REQUIRE(whole.segments.size() == 1);
  Scene reference = s.scene(RenderSettings::Boundary::Voxel, true);
  const auto& r = s.topology.valueRange;
  reference.groups.clear();
  reference.defaultTransferFunction = flat(r[0], r[1], {{s.saddle - 1e-9 * (r[1] - r[0]), 0}, {s.saddle, 1}});
  const Image expected = render(s.volume, whole, reference);
  REQUIRE(lit(expected) > 1500);

  for (bool skipping : {true, false}) {
    const Image exact = render(s.volume, s.segmentation, s.scene(RenderSettings::Boundary::Exact, skipping));
    const Image voxel = render(s.volume, s.segmentation, s.scene(RenderSettings::Boundary::Voxel, skipping));
    const int64_t exactOff = differing(exact, expected), voxelOff = differing(voxel, expected);
    std::printf("boundary: skipping %d: %lld lit pixels; differ from the isosurface: exact %lld, voxel %lld\n",
                int(skipping), (long long)lit(expected), (long long)exactOff, (long long)voxelOff);
    CHECK(exactOff <= lit(expected) / 200);  // within half a percent of the silhouette
    CHECK(voxelOff >= 5 * exactOff + 20);    // measurably worse
  }
}

TEST_CASE("exact boundaries keep the same bits for any thread count", "[render]") {
  const Setup s;
  const Scene scene = s.scene(RenderSettings::Boundary::Exact, true);
  const Image one = render(s.volume, s.segmentation, scene, 1), two = render(s.volume, s.segmentation, scene, 2);
  CHECK(one.rgb == two.rgb);
}

// Where a step crosses the boundary, splitting it there (at the crossing found by bisection on the
// field) gives each part its own segment's transfer function: at a coarse step the image is nearer
// the fine-step one than without the split, which is what one transfer function stepping at the
// saddle value over the unsegmented volume gives (its samples change opacity only at samples).

TEST_CASE("steps split at boundaries approach the fine-step image", "[render]") {
  const Setup s;
  const auto& r = s.topology.valueRange;
  auto semi = [&](double step) {
    Scene scene = s.scene(RenderSettings::Boundary::Exact, true);
    scene.groups[0].transferFunction = flat(r[0], r[1], {{r[0], 0.3}});
    scene.render.step = step;
    return scene;
  };
  const Image fine = render(s.volume, s.segmentation, semi(1.0 / 16));
  const Image split = render(s.volume, s.segmentation, semi(2));
  Segmentation whole = segmentAtThreshold(s.topology.tree, s.topology.pruning, 1e300, true);
  Scene unsplit = semi(2);
  unsplit.groups.clear();
  unsplit.defaultTransferFunction = flat(r[0], r[1], {{s.saddle - 1e-9 * (r[1] - r[0]), 0}, {s.saddle, 0.3}});
  const Image steps = render(s.volume, whole, unsplit);
  auto rmse = [&](const Image& a) {
    double sum = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) sum += double(a.rgb[i] - fine.rgb[i]) * (a.rgb[i] - fine.rgb[i]);
    return std::sqrt(sum / double(a.rgb.size()));
  };
  std::printf("boundary: step 2 against step 1/16: split %.5f, unsplit %.5f RMSE\n", rmse(split), rmse(steps));
  CHECK(rmse(split) < 0.8 * rmse(steps));  // measured: 0.66
  // Splitting reads the field between samples; skipping empty space changes none of it.
  Scene noSkipping = semi(2);
  noSkipping.render.skipping = false;
  CHECK(render(s.volume, s.segmentation, noSkipping).rgb == split.rgb);
}
