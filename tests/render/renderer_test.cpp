// The renderer's promises: the same bits for any thread count, hiding a segment changes only the
// pixels that see it, segmentation with one shared transfer function changes nothing, cancelled
// passes and previews, and no extreme input gives a NaN or infinite pixel.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/renderer.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

TEST_CASE("after k passes the image is the same bits for 1, 2 and 16 threads", "[render]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.render.shading = true;
  const Image one = render(v, s, 3, 1);
  CHECK(litPixels(one) > 100);
  CHECK(one.rgb == render(v, s, 3, 2).rgb);
  CHECK(one.rgb == render(v, s, 3, 16).rgb);
}

TEST_CASE("hiding a segment changes only pixels whose rays reach its voxels", "[render]") {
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

TEST_CASE("hiding through setScene equals building with the segment hidden", "[render]") {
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

TEST_CASE("segments sharing one transfer function render as the unsegmented volume", "[render]") {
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

TEST_CASE("skipping empty space moves no sample: the image is the same with it off", "[render]") {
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

TEST_CASE("a segment shown alone is drawn where the exact rule reaches it, also in leaves without its voxels",
          "[render]") {
  // Many small segments: a sample between two corners of other segments can take one between them
  // in the hierarchy, in a leaf that holds none of its voxels; skipping must still march there. And
  // no sample past the volume's face is drawn, whose clamped corners could give it a shown segment.
  const Volume v = manyBumps();
  Scene s = sceneFor(v, 0.6);
  s.persistence = 0.002;
  s.relative = true;
  s.render.width = s.render.height = 48;
  const Segmented seg = segment(v, s);
  const uint32_t segments = uint32_t(seg.segmentation.segments.size());
  REQUIRE(segments > 8);
  int drawn = 0, differ = 0;
  // Every seventh segment (of about 1500; all of them pass too, in 3 minutes).
  for (uint32_t shown = 0; shown < segments; shown += 7) {
    s.hidden.clear();
    for (uint32_t h = 0; h < segments; ++h)
      if (h != shown) s.hidden.push_back(h);
    Scene off = s;
    off.render.skipping = false;
    const Image a = render(v, s, 1), b = render(v, off, 1);
    if (a.rgb != b.rgb) WARN("segment " << shown << " shown alone: " << differingPixels(a, b) << " pixels differ");
    differ += a.rgb != b.rgb;
    drawn += litPixels(b) > 0;
  }
  CHECK(differ == 0);
  CHECK(drawn > 100);
}

TEST_CASE("a segment between its corners' is drawn as hiding and showing others uncovers it", "[render]") {
  // In the window every segment is built: a reach brick is traversed only while no shown brick of
  // its leaf covers its cells. Hiding the covers, or a transfer function transparent over them,
  // must bring it back, and showing them again take it out, as building afresh without skipping.
  const Volume v = manyBumps();
  Scene s = sceneFor(v, 0.6);
  s.persistence = 0.002;
  s.relative = true;
  s.render.width = s.render.height = 48;
  const auto range = valueRange(v);
  const double middle = 0.5 * (range[0] + range[1]);
  const Segmented seg = segment(v, s);
  const uint32_t segments = uint32_t(seg.segmentation.segments.size());
  RendererOptions all;
  all.allSegments = true;
  Renderer r(v, seg.segmentation, s, all);
  // Everything shown, every second or third segment hidden, then segments shown alone.
  std::vector<std::vector<uint32_t>> hidden(3);
  for (uint32_t id = 0; id < segments; ++id) (id % 2 ? hidden[1] : hidden[2]).push_back(id);
  for (uint32_t shown = 3; shown < segments; shown += segments / 24) {
    hidden.emplace_back();
    for (uint32_t id = 0; id < segments; ++id)
      if (id != shown) hidden.back().push_back(id);
  }
  int drawn = 0;
  for (const double low : {range[0], middle})
    for (size_t pattern = 0; pattern < hidden.size(); ++pattern) {
      s.hidden = hidden[pattern];
      s.defaultTransferFunction = ramp(low, range[1], 0.6);
      r.setScene(s);
      r.renderPass();
      Scene off = s;
      off.render.skipping = false;
      Renderer built(v, seg.segmentation, off, all);
      built.renderPass();
      const Image fresh = built.image();
      drawn += litPixels(fresh) > 0;
      if (differingPixels(r.image(), fresh)) WARN("pattern " << pattern << " from " << low << " differs");
      CHECK(differingPixels(r.image(), fresh) == 0);
      // As the command line builds it: the shown segments and the leaves they reach.
      CHECK(differingPixels(render(v, s, 1), fresh) == 0);
    }
  CHECK(drawn > 20);
}

TEST_CASE("chunks marched whole where the bricks cover them change no pixel either", "[render]") {
  // Everything shown and faintly visible: the bricks cover the rays, so after a packet's first
  // chunk the marcher marches chunks whole instead of collecting their bricks.
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.defaultTransferFunction.opacity = {{0, 0.05}, {1.2, 0.05}};
  s.render.shading = true;
  for (auto rule : {RenderSettings::Boundary::Exact, RenderSettings::Boundary::Voxel}) {
    s.render.boundary = rule;
    Scene off = s;
    off.render.skipping = false;
    const Image a = render(v, s, 2, 2), b = render(v, off, 2, 2), one = render(v, s, 2, 1);
    CHECK(litPixels(a) > 300);
    CHECK(a.rgb == b.rgb);
    CHECK(a.rgb == one.rgb);
  }
}

TEST_CASE("byte blocks render as float blocks do", "[render]") {
  const Volume f =
      floatVolume({20, 17, 15}, [](int x, int y, int z) { return std::round(200 * gaussian(x, y, z, 9, 8, 7, 4)); });
  Volume b = makeVolume(f.dims, ScalarType::UInt8, "bytes");
  for (int64_t i = 0; i < f.voxelCount(); ++i) b.data<uint8_t>()[i] = uint8_t(f.data<float>()[i]);
  Scene s = segmentedScene(f);
  s.render.shading = true;
  const Image bytes = render(b, s);
  CHECK(litPixels(bytes) > 100);
  CHECK(bytes.rgb == render(f, s).rgb);
}

TEST_CASE("a cancelled pass leaves the image as it was", "[render]") {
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

TEST_CASE("the preview is a reduced pass of the same view", "[render]") {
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

TEST_CASE("extreme inputs give finite pixels", "[render]") {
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
  SECTION("shaded samples past the volume's corner (the exact rule's sample after a span)") {
    // Bright at the first leaf's corner: rays leaving through it take a shaded sample up to a
    // step beyond, where the gradient's reads must stay in the block (ASan watches).
    const Volume corner = floatVolume({16, 16, 16}, [](int x, int y, int z) {
      return gaussian(x, y, z, 1, 1, 1, 5) + 0.8 * gaussian(x, y, z, 11, 11, 11, 3);
    });
    Scene s = segmentedScene(corner);
    s.render.shading = true;
    s.camera = Camera{{40, 40, 40}, {-0.5, -0.5, -0.5}, {0, 0, 1}, 12};
    for (double step : {0.9, 1.7, 2.5}) {
      s.render.step = step;
      const Image image = render(corner, s, 2, 1);
      CHECK(allFinite(image));
      CHECK(litPixels(image) > 0.2 * image.width * image.height);
    }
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

TEST_CASE("a scene naming segments that do not exist is an error naming the scene", "[render]") {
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

TEST_CASE("the renderer's build tells its stages", "[render]") {
  const Volume v = test::twoBumps();
  const Scene s = test::segmentedScene(v);
  const test::Segmented seg = test::segment(v, s);
  Progress progress;
  RendererOptions options;
  options.progress = &progress;
  const Renderer r(v, seg.segmentation, s, options);
  const Progress::Snapshot last = progress.snapshot();
  CHECK(last.stage == "Embree bricks");
  CHECK(last.total == kBuildStages);
  CHECK(last.done == kBuildStages - 1);
}
