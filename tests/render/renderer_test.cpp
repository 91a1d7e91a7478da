// The renderer's promises: the same bits for any thread count, hiding a segment changes only the
// pixels that see it, segmentation with one shared transfer function changes nothing, and no
// extreme input gives a NaN or infinite pixel.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "../topology/test_volumes.h"
#include "render/brick_bvh.h"
#include "render/grids/segment_volume.h"
#include "render/renderer.h"
#include "render/transfer_table.h"
#include "render/visible_cells.h"
#include "topology/topology.h"

using namespace topovol;
using topovol::test::floatVolume;
using topovol::test::gaussian;

namespace {

TransferFunction ramp(double lo, double hi, double opacity) {
  TransferFunction tf;
  tf.opacity = {{lo, 0}, {hi, opacity}};
  namedColorMap("viridis", lo, hi, tf.color);
  tf.colorMapName = "viridis";
  return tf;
}

Scene sceneFor(const Volume& v, double opacity = 0.3) {
  const auto range = valueRange(v);
  Scene s;
  s.file = "test scene";
  s.defaultTransferFunction = ramp(range[0], range[1], opacity);
  s.render.width = 40;
  s.render.height = 32;
  s.render.step = 0.7;
  return s;
}

// Two bumps: the contour tree at 10 % keeps the two peaks apart from the rest.
Volume twoBumps() {
  return floatVolume({24, 20, 18}, [](int x, int y, int z) {
    return gaussian(x, y, z, 7, 9, 9, 3.5) + 0.8 * gaussian(x, y, z, 16, 10, 8, 3);
  });
}

// The scene at 10 % persistence: the peaks apart from the rest.
Scene segmentedScene(const Volume& v) {
  Scene s = sceneFor(v);
  s.persistence = 0.1;
  s.relative = true;
  return s;
}

struct Segmented {
  Topology topology;
  Segmentation segmentation;
};

Segmented segment(const Volume& v, const Scene& s) {
  Segmented out{computeTopology(v, s.tree), {}};
  const double threshold = s.relative ? absoluteThreshold(out.topology, s.persistence) : s.persistence;
  out.segmentation = segmentAtThreshold(out.topology.tree, out.topology.pruning, threshold, true);
  return out;
}

Image render(const Volume& v, const Scene& s, int passes = 2, int threads = 2) {
  const Segmented seg = segment(v, s);
  Image image;
  // Raising the limit lets 16 threads really run on a 2-core machine (oversubscribed).
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  tbb::task_arena(threads).execute([&] {
    Renderer r(v, seg.segmentation, s);
    for (int p = 0; p < passes; ++p) r.renderPass();
    image = r.image();
  });
  return image;
}

bool allFinite(const Image& image) {
  for (float c : image.rgb)
    if (!std::isfinite(c) || c < 0) return false;
  return true;
}

int differingPixels(const Image& a, const Image& b, float tolerance = 0) {
  int n = 0;
  for (size_t p = 0; p < a.rgb.size(); p += 3)
    for (int c = 0; c < 3; ++c)
      if (std::abs(a.rgb[p + c] - b.rgb[p + c]) > tolerance) {
        ++n;
        break;
      }
  return n;
}

// Pixels that are not black (the scenes here have a black background).
int litPixels(const Image& image) { return differingPixels(image, Image(image.width, image.height)); }

// The largest segment that ends at a maximum: one of the bumps.
uint32_t peakSegment(const Segmentation& seg) {
  int64_t best = -1;
  for (uint32_t s = 0; s < seg.segments.size(); ++s)
    if (seg.segments[s].upperType == NodeType::Maximum &&
        (best < 0 || seg.segments[s].stats.voxelCount > seg.segments[best].stats.voxelCount))
      best = s;
  REQUIRE(best >= 0);
  return uint32_t(best);
}

}  // namespace

TEST_CASE("after k passes the image is the same bits for 1, 2 and 16 threads", "[renderer]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.render.shading = true;
  const Image one = render(v, s, 3, 1);
  CHECK(litPixels(one) > 100);
  CHECK(one.rgb == render(v, s, 3, 2).rgb);
  CHECK(one.rgb == render(v, s, 3, 16).rgb);
}

TEST_CASE("hiding a segment changes only pixels whose rays reach its voxels", "[renderer]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  const Segmented seg = segment(v, s);
  REQUIRE(seg.segmentation.segments.size() >= 3);
  const uint32_t peak = peakSegment(seg.segmentation);

  const Image all = render(v, s);
  Scene hidden = s;
  hidden.hidden = {peak};
  const Image without = render(v, hidden);
  // Where the peak's voxels are: the peak alone, every value visible.
  Scene alone = s;
  alone.defaultTransferFunction.opacity = {{0, 0.5}};
  for (uint32_t id = 0; id < seg.segmentation.segments.size(); ++id)
    if (id != peak) alone.hidden.push_back(id);
  const Image footprint = render(v, alone);

  const int changed = differingPixels(all, without);
  CHECK(changed > 20);
  int outside = 0;
  for (size_t p = 0; p < all.rgb.size(); p += 3) {
    const bool differs =
        all.rgb[p] != without.rgb[p] || all.rgb[p + 1] != without.rgb[p + 1] || all.rgb[p + 2] != without.rgb[p + 2];
    const bool seen = footprint.rgb[p] > 0 || footprint.rgb[p + 1] > 0 || footprint.rgb[p + 2] > 0;
    if (differs && !seen) ++outside;
  }
  CHECK(outside == 0);
  CHECK(changed < all.width * all.height);
}

TEST_CASE("hiding through setScene equals building with the segment hidden", "[renderer]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  const Segmented seg = segment(v, s);
  Scene hidden = s;
  hidden.hidden = {peakSegment(seg.segmentation)};
  Renderer r(v, seg.segmentation, s);
  REQUIRE(r.canApply(hidden));
  r.setScene(hidden);
  r.renderPass();
  r.renderPass();
  CHECK(r.image().rgb == render(v, hidden).rgb);
  // A renderer built without the segment cannot show it again without a rebuild.
  Renderer without(v, seg.segmentation, hidden);
  CHECK_FALSE(without.canApply(s));
  RendererOptions all;
  all.allSegments = true;
  CHECK(Renderer(v, seg.segmentation, hidden, all).canApply(s));
}

TEST_CASE("segments sharing one transfer function render as the unsegmented volume", "[renderer]") {
  const Volume v = twoBumps();
  Scene whole = sceneFor(v);
  whole.persistence = 1e9;  // one segment
  Scene parts = whole;
  parts.persistence = 0;  // every arc its own segment
  const Segmented seg = segment(v, parts);
  REQUIRE(seg.segmentation.segments.size() > 5);
  SegmentGroup group{"all", {}, parts.defaultTransferFunction};
  for (uint32_t id = 0; id < seg.segmentation.segments.size(); id += 2) group.segments.push_back(id);
  parts.groups = {group};
  for (bool shading : {false, true}) {
    whole.render.shading = parts.render.shading = shading;
    const Image a = render(v, whole), b = render(v, parts);
    CHECK(litPixels(a) > 100);
    CHECK(differingPixels(a, b, 1e-6f) == 0);
  }
}

TEST_CASE("skipping empty space moves no sample: the image is the same with it off", "[renderer]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.defaultTransferFunction.opacity = {{0, 0}, {0.3, 0}, {0.6, 0.2}, {1.2, 0.6}};  // much is transparent
  const Segmented seg = segment(v, s);
  s.hidden = {peakSegment(seg.segmentation)};
  for (bool shading : {false, true}) {
    s.render.shading = shading;
    Scene off = s;
    off.render.skipping = false;
    const Image a = render(v, s, 3), b = render(v, off, 3);
    CHECK(litPixels(a) > 100);
    CHECK(a.rgb == b.rgb);
  }
}

TEST_CASE("a ray's hits find each leaf once, however many share a slot", "[renderer]") {
  RayHits hits;
  for (int round = 0; round < 2; ++round) {  // the second after clear(): nothing of the first is left
    hits.clear();
    std::vector<uint32_t> added;
    for (uint32_t i = 0; i < 300; ++i) added.push_back(i % 3 == 0 ? i * 64 : i * 7 + uint32_t(round));  // many collide
    for (uint32_t c : added) {
      if (hits.contains(c)) continue;
      hits.add(c, float(c), float(c) + 1);
    }
    for (uint32_t c : added) CHECK(hits.contains(c));
    for (uint32_t c : {1u, 65u, 129u, 100000u, 6400001u}) CHECK_FALSE(hits.contains(c));
    const size_t count = hits.leaves.size();
    hits.add(added.back(), -5, 0);  // merges into the leaf's interval
    hits.add(added[1], 1e6f, 2e6f);
    CHECK(hits.leaves.size() == count);
    for (const LeafHit& h : hits.leaves) {
      if (h.leaf == added.back()) CHECK((h.enter == -5 && h.exit == float(h.leaf) + 1));
      if (h.leaf == added[1]) CHECK((h.enter == float(h.leaf) && h.exit == 2e6f));
    }
  }
}

TEST_CASE("a brick's visible box holds every sample of its segment that can be visible", "[renderer]") {
  const Volume v = twoBumps();
  const Segmented seg = segment(v, segmentedScene(v));
  const auto range = valueRange(v);
  const std::vector<TransferTable> tables{TransferTable(ramp(0.4, 1.2, 0.5), range[0], range[1], 1)};
  const std::vector<char> all(seg.segmentation.segments.size(), 1);
  const BrickPool pool = SegmentVolume(v, seg.segmentation, all, 1).bricks();
  const std::vector<Box3> boxes =
      visibleSpace(pool, {}, std::vector<uint32_t>(pool.bricks.size(), 0), tables).brickBoxes;
  int tighter = 0, empty = 0;
  for (size_t b = 0; b < boxes.size(); ++b) {
    if (boxes[b].empty()) {
      ++empty;
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      CHECK(boxes[b].lo[a] >= pool.bricks[b].box.lo[a]);
      CHECK(boxes[b].hi[a] <= pool.bricks[b].box.hi[a]);
    }
    tighter += boxes[b].lo != pool.bricks[b].box.lo || boxes[b].hi != pool.bricks[b].box.hi;
  }
  CHECK(tighter > 0);
  CHECK(empty > 0);
  // Points all over the volume, each with its value interpolated from the volume itself and the
  // segment of its nearest voxel: where that can be seen, it lies in that brick's box.
  auto value = [&](int x, int y, int z) {
    auto clamp = [](int i, int64_t n) { return std::clamp<int64_t>(i, 0, n - 1); };
    return double(
        v.data<float>()[clamp(x, v.dims[0]) + v.dims[0] * (clamp(y, v.dims[1]) + v.dims[1] * clamp(z, v.dims[2]))]);
  };
  uint64_t state = 12345;
  auto uniform = [&] {
    return double((state = state * 6364136223846793005u + 1442695040888963407u) >> 11) / double(1ull << 53);
  };
  int visible = 0;
  for (int n = 0; n < 200000; ++n) {
    std::array<double, 3> p;
    std::array<int, 3> i, nearest;
    std::array<double, 3> f;
    for (int a = 0; a < 3; ++a) {
      p[a] = -0.5 + uniform() * double(v.dims[a]);
      i[a] = int(std::floor(p[a]));
      f[a] = p[a] - i[a];
      nearest[a] = std::clamp(int(std::floor(p[a] + 0.5)), 0, int(v.dims[a] - 1));
    }
    double sample = 0;
    for (int k = 0; k < 8; ++k) {
      const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
      sample += (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]) *
                value(i[0] + dx, i[1] + dy, i[2] + dz);
    }
    if (!(tables[0].lookup(sample).alpha > 0)) continue;
    ++visible;
    const uint32_t segment =
        seg.segmentation.voxelSegment[nearest[0] + v.dims[0] * (nearest[1] + v.dims[1] * nearest[2])];
    const int32_t leaf =
        pool.leafIndex[nearest[0] / 8 + pool.leafDims[0] * (nearest[1] / 8 + pool.leafDims[1] * (nearest[2] / 8))];
    REQUIRE(leaf >= 0);
    auto brick = std::find_if(pool.bricks.begin(), pool.bricks.end(),
                              [&](const Brick& k) { return k.leaf == uint32_t(leaf) && k.segment == segment; });
    REQUIRE(brick != pool.bricks.end());
    const Box3& box = boxes[brick - pool.bricks.begin()];
    bool inside = !box.empty();
    for (int a = 0; a < 3; ++a) inside = inside && p[a] >= box.lo[a] - 1e-4 && p[a] <= box.hi[a] + 1e-4;
    if (!inside) FAIL("visible sample at " << p[0] << ", " << p[1] << ", " << p[2] << " outside its brick's box");
  }
  CHECK(visible > 10000);
}

TEST_CASE("blocks are bytes exactly when every value is one, and render the same", "[renderer]") {
  const Volume f =
      floatVolume({20, 17, 15}, [](int x, int y, int z) { return std::round(200 * gaussian(x, y, z, 9, 8, 7, 4)); });
  Volume b = makeVolume(f.dims, ScalarType::UInt8, "bytes");
  for (int64_t i = 0; i < f.voxelCount(); ++i) b.data<uint8_t>()[i] = uint8_t(f.data<float>()[i]);
  Scene s = segmentedScene(f);
  s.render.shading = true;
  const Image bytes = render(b, s);
  CHECK(litPixels(bytes) > 100);
  CHECK(bytes.rgb == render(f, s).rgb);

  const Segmented seg = segment(b, s);
  const std::vector<char> all(seg.segmentation.segments.size(), 1);
  const BrickPool pool = SegmentVolume(b, seg.segmentation, all, 2).bricks();
  CHECK(pool.values.empty());
  CHECK(pool.bytes8.size() == pool.leaves.size() * pool.blockSize());
  Volume fractional = f;
  fractional.data<float>()[0] = 0.5f;
  const Segmented seg2 = segment(fractional, s);
  const std::vector<char> all2(seg2.segmentation.segments.size(), 1);
  const BrickPool floats = SegmentVolume(fractional, seg2.segmentation, all2, 2).bricks();
  CHECK(floats.bytes8.empty());
  CHECK(floats.values.size() == floats.leaves.size() * floats.blockSize());
}

TEST_CASE("the transfer table follows evaluate and correctOpacity", "[renderer]") {
  TransferFunction tf = ramp(0, 255, 0.8);
  tf.opacity = {{0, 0}, {40, 0}, {41, 0.9}, {200, 0.2}, {255, 1}};
  for (float ratio : {0.25f, 1.0f, 4.0f}) {
    const TransferTable table(tf, 0, 255, ratio);
    double worst = 0;
    for (double v = -10; v <= 265; v += 0.013) {
      const Rgba exact = evaluate(tf, v), fast = table.lookup(v);
      // Within one table entry of a kink the table interpolates across it.
      const bool nearKink = std::abs(v - 40) < 0.07 || std::abs(v - 41) < 0.07 || std::abs(v - 200) < 0.07;
      if (nearKink) continue;
      worst = std::max(worst, double(std::abs(correctOpacity(exact.alpha, ratio) - fast.alpha)));
      if (exact.alpha == 0) continue;  // a transparent sample's colour is never used (the table skips it)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::abs(exact.rgb[c] - fast.rgb[c])));
    }
    CHECK(worst < 5e-3);
    for (int i = 0; i < 4096; i += 7) {  // exact at the entries
      const double v = 255.0 * i / 4095;
      CHECK(table.lookup(v).alpha == Approx(correctOpacity(evaluate(tf, v).alpha, ratio)).margin(1e-6));
    }
    CHECK(table.transparentOver(0, 39.9));
    CHECK_FALSE(table.transparentOver(0, 40.5));
  }
}

TEST_CASE("transparency of many ranges at once is never wrongly true, and rarely more cautious", "[renderer]") {
  TransferFunction tf = ramp(0, 255, 0.8);
  tf.opacity = {{0, 0}, {40, 0}, {41, 0.9}, {200, 0.2}, {220, 0}, {255, 0}};
  struct Case {
    double lo, hi;  // the table's value range
  };
  for (const Case c : {Case{0, 255}, Case{-3.4e38, 3.4e38}, Case{7, 7}}) {
    const TransferTable table(tf, c.lo, c.hi, 1);
    std::vector<float> lo, hi;
    uint64_t state = 99;
    auto uniform = [&] {
      return double((state = state * 6364136223846793005u + 1442695040888963407u) >> 11) / double(1ull << 53);
    };
    for (int i = 0; i < 20000; ++i) {
      const double a = -20 + 300 * uniform(), b = a + 30 * uniform() * uniform();
      const double scale = c.hi - c.lo > 1e30 ? 1e36 : 1;  // spread over the huge range too
      lo.push_back(float(a * scale)), hi.push_back(float(b * scale));
    }
    for (float extreme : {-INFINITY, -3.4e38f, 3.4e38f, INFINITY}) lo.push_back(extreme), hi.push_back(extreme);
    std::vector<char> batch(lo.size());
    table.transparentOver(lo.data(), hi.data(), int(lo.size()), reinterpret_cast<bool*>(batch.data()));
    int agree = 0;
    for (size_t i = 0; i < lo.size(); ++i) {
      const bool one = table.transparentOver(lo[i], hi[i]);
      if (batch[i]) CHECK(one);  // a true is always right
      agree += bool(batch[i]) == one;
    }
    CHECK(agree > 0.98 * double(lo.size()));
  }
}

TEST_CASE("a cancelled pass leaves the image as it was", "[renderer]") {
  const Volume v = twoBumps();
  const Scene s = sceneFor(v);
  const Segmented seg = segment(v, s);
  Renderer r(v, seg.segmentation, s);
  r.renderPass();
  const Image before = r.image();
  const std::atomic<bool> cancel{true};
  CHECK(r.renderPass(&cancel).cancelled);
  CHECK(r.passes() == 1);
  CHECK(r.image().rgb == before.rgb);
  const std::atomic<bool> goOn{false};
  CHECK_FALSE(r.renderPass(&goOn).cancelled);
  CHECK(r.passes() == 2);
  CHECK(r.image().rgb == render(v, s, 2).rgb);  // the same as two passes never interrupted
}

TEST_CASE("the preview is a reduced pass of the same view", "[renderer]") {
  const Volume v = twoBumps();
  const Scene s = sceneFor(v);
  const Segmented seg = segment(v, s);
  Renderer r(v, seg.segmentation, s);
  const PassStats preview = r.renderPreview();
  CHECK(preview.rays == 10 * 8);
  const PassStats pass = r.renderPass();
  CHECK(pass.rays == 40 * 32);
  const Image& p = r.preview();
  REQUIRE(p.width == 10);
  REQUIRE(p.height == 8);
  REQUIRE(allFinite(p));
  // The same view: about the same share of the image is lit.
  const double litPreview = double(litPixels(p)) / (10 * 8), litFull = double(litPixels(r.image())) / (40 * 32);
  CHECK(litPreview > 0.1);
  CHECK(std::abs(litPreview - litFull) < 0.1);
}

TEST_CASE("extreme inputs give finite pixels", "[renderer]") {
  const Volume bumps = twoBumps();
  SECTION("camera inside the volume") {
    Scene s = sceneFor(bumps);
    s.camera = Camera{{11, 9.5, 8.5}, {30, 9.5, 8.5}, {0, 0, 1}, 90};
    const Image image = render(bumps, s);
    CHECK(allFinite(image));
    CHECK(litPixels(image) > 0.9 * image.width * image.height);
  }
  SECTION("rays grazing the volume's faces") {
    Scene s = sceneFor(bumps, 1.0);
    s.camera = Camera{{-0.5, -40, -0.5}, {-0.5, 0, -0.5}, {0, 0, 1}, 20};
    CHECK(allFinite(render(bumps, s)));
  }
  SECTION("tiny and huge steps") {
    const Volume small = floatVolume({6, 5, 4}, [](int x, int y, int z) { return x + y + z; });
    for (double step : {1e-4, 100.0}) {
      Scene s = sceneFor(small);
      s.render.width = s.render.height = 8;
      s.render.step = step;
      const Image image = render(small, s, 1);
      CHECK(allFinite(image));
      if (step < 1) CHECK(litPixels(image) > 0);  // at 100 voxels most rays take no sample at all
    }
  }
  SECTION("huge steps with exact boundaries read nothing outside the volume") {
    for (double step : {32.0, 1e6}) {
      Scene s = sceneFor(bumps);
      s.render.boundary = RenderSettings::Boundary::Exact;
      s.render.step = step;
      CHECK(allFinite(render(bumps, s, 2)));
    }
  }
  SECTION("a camera beyond what Embree's float rays hold is not traced, and does not abort") {
    Scene s = sceneFor(bumps);
    s.camera = Camera{{1e300, 1e300, 1e300}, {10, 9.5, 8.5}, {0, 0, 1}, 30};
    const Image image = render(bumps, s, 1);
    CHECK(allFinite(image));
    CHECK(litPixels(image) == 0);
  }
  SECTION("opacity 1 everywhere stops at the first sample") {
    Scene s = sceneFor(bumps, 1.0);
    s.defaultTransferFunction.opacity = {{0, 1}};
    s.render.termination = 1;
    const Image image = render(bumps, s);
    CHECK(allFinite(image));
    CHECK(litPixels(image) > 100);
  }
  SECTION("volumes of one voxel and one slice") {
    for (Dims d : {Dims{1, 1, 1}, Dims{1, 9, 7}, Dims{9, 1, 1}}) {
      const Volume v = floatVolume(d, [](int x, int y, int z) { return x + 2 * y + 3 * z; });
      Scene s = sceneFor(v, 0.8);
      s.defaultTransferFunction.opacity = {{0, 0.8}};
      s.render.shading = true;
      const Image image = render(v, s);
      CHECK(allFinite(image));
      CHECK(litPixels(image) > 0);
    }
  }
  SECTION("values at float's limits, shaded") {
    const float big = std::numeric_limits<float>::max();
    const Volume v = floatVolume({9, 8, 7}, [&](int x, int y, int z) { return ((x + y + z) % 2 ? big : -big); });
    Scene s = sceneFor(v, 0.5);
    s.render.shading = true;
    const Image image = render(v, s);
    CHECK(allFinite(image));
    CHECK(litPixels(image) > 0);
  }
  SECTION("anisotropic spacing keeps the world-space shape") {
    Volume v = floatVolume({16, 16, 4}, [](int x, int y, int z) { return 1.0; });
    v.spacing = {1, 1, 4};  // a 16 x 16 x 16 cube in world units
    Scene s = sceneFor(v);
    s.defaultTransferFunction.opacity = {{0, 1}};
    s.render.width = s.render.height = 33;
    s.camera = Camera{{7.5, -60, 6}, {7.5, 7.5, 6}, {0, 0, 1}, 30};  // looking along +y
    const Image image = render(v, s, 1);
    REQUIRE(allFinite(image));
    // The footprint is as tall as it is wide.
    int minX = 99, maxX = -1, minY = 99, maxY = -1;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (image.pixel(x, y)[0] + image.pixel(x, y)[1] + image.pixel(x, y)[2] > 0) {
          minX = std::min(minX, x), maxX = std::max(maxX, x), minY = std::min(minY, y), maxY = std::max(maxY, y);
        }
    CHECK(maxX - minX > 5);
    CHECK(std::abs((maxX - minX) - (maxY - minY)) <= 1);
  }
}

TEST_CASE("a scene naming segments that do not exist is an error naming the scene", "[renderer]") {
  const Volume v = twoBumps();
  Scene s = sceneFor(v);
  s.file = "my_scene.json";
  const Segmented seg = segment(v, s);
  const auto count = uint32_t(seg.segmentation.segments.size());
  Scene bad = s;
  bad.hidden = {count};
  CHECK_THROWS_WITH(Renderer(v, seg.segmentation, bad),
                    Catch::Contains("my_scene.json") && Catch::Contains("hidden") && Catch::Contains("does not exist"));
  bad = s;
  bad.groups = {{"a", {0}, s.defaultTransferFunction}, {"b", {0}, s.defaultTransferFunction}};
  CHECK_THROWS_WITH(Renderer(v, seg.segmentation, bad),
                    Catch::Contains("groups[1]") && Catch::Contains("already in groups[0]"));
}
