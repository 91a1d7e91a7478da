// Pre-integrated classification in the renderer: what skipping and thread counts promise for point
// samples holds for it too (the same bits), under both boundary rules, with hidden segments and
// with more than one transfer function, from the smallest to huge steps; hiding through setScene
// equals building without the segment; a thin feature a step would miss shows.
#include <catch2/catch.hpp>

#include "render/renderer.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

namespace {

// Two bumps with the peak hidden, much transparent, and the second bump in a group of its own.
Scene integratedScene(const Volume& v, RenderSettings::Boundary rule) {
  Scene s = segmentedScene(v);
  s.defaultTransferFunction.opacity = {{0, 0}, {0.3, 0}, {0.6, 0.2}, {1.2, 0.6}};
  s.render.boundary = rule;
  s.render.classification = RenderSettings::Classification::Preintegrated;
  return s;
}

}  // namespace

TEST_CASE("pre-integrated, skipping and thread counts change no pixel", "[render]") {
  const Volume v = twoBumps();
  for (auto [rule, split] : {std::pair{RenderSettings::Boundary::Exact, true}, {RenderSettings::Boundary::Voxel, true},
                             {RenderSettings::Boundary::Exact, false}, {RenderSettings::Boundary::Voxel, false}}) {
    Scene s = integratedScene(v, rule);
    const Segmented seg = segment(v, s);
    const uint32_t peak = peakSegment(seg.segmentation);
    if (split) {
      s.hidden = {peak};
      // Another segment with its own, sharper function: boundaries between two tables.
      SegmentGroup sharp{"sharp", {}, ramp(0.2, 0.5, 0.7)};
      for (uint32_t id = 0; id < seg.segmentation.segments.size(); ++id)
        if (id != peak && id % 2) sharp.segments.push_back(id);
      s.groups = {sharp};
    }  // else one table: every leaf takes it, and transparent voxel cells are skipped
    // Reaching one leaf (with voxel cells skipped up to a step of one voxel), two, and all.
    for (double step : {0.3, 1.0, 2.5, 7.0, 40.0}) {
      for (bool shading : {false, true}) {
        s.render.step = step;
        s.render.shading = shading;
        Scene off = s;
        off.render.skipping = false;
        INFO("rule " << int(rule) << ", two tables " << split << ", step " << step << ", shading " << shading);
        const Image a = render(v, s, 2, 2), b = render(v, off, 2, 2), one = render(v, s, 2, 1);
        if (step < 5) CHECK(litPixels(a) > 100);
        CHECK(allFinite(a));
        CHECK(differingPixels(a, b) == 0);
        CHECK(a.rgb == one.rgb);
      }
    }
  }
}

TEST_CASE("pre-integrated, hiding through setScene equals building with the segment hidden", "[render]") {
  const Volume v = twoBumps();
  for (auto rule : {RenderSettings::Boundary::Exact, RenderSettings::Boundary::Voxel}) {
    Scene s = integratedScene(v, rule);
    s.render.step = 1.5;
    const Segmented seg = segment(v, s);
    Scene hidden = s;
    hidden.hidden = {peakSegment(seg.segmentation)};
    RendererOptions all;
    all.allSegments = true;  // as the window builds it
    Renderer r(v, seg.segmentation, s, all);
    r.setScene(hidden);
    r.renderPass();
    r.renderPass();
    CHECK(differingPixels(r.image(), render(v, hidden)) == 0);
  }
}

TEST_CASE("pre-integrated, a shell thinner than the step shows where point samples break it up", "[render]") {
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.persistence = 1e9;  // one segment
  s.relative = false;
  // Visible only between 0.40 and 0.41: a thin shell around each bump.
  s.defaultTransferFunction.opacity = {{0, 0}, {0.4, 0}, {0.4001, 0.8}, {0.41, 0.8}, {0.4101, 0}};
  s.render.step = 0.05;
  const Image reference = render(v, s, 2);
  s.render.step = 2;
  const Image point = render(v, s, 2);
  s.render.classification = RenderSettings::Classification::Preintegrated;
  const Image integrated = render(v, s, 2);
  auto error = [&](const Image& image) {
    double sum = 0;
    for (size_t i = 0; i < image.rgb.size(); ++i) sum += std::abs(image.rgb[i] - reference.rgb[i]);
    return sum / double(image.rgb.size());
  };
  INFO("mean error: point " << error(point) << ", pre-integrated " << error(integrated));
  CHECK(litPixels(reference) > 50);
  CHECK(error(integrated) < 0.5 * error(point));
}

TEST_CASE("pre-integrated, extreme inputs give finite pixels", "[render]") {
  const Volume v = twoBumps();
  for (auto rule : {RenderSettings::Boundary::Exact, RenderSettings::Boundary::Voxel}) {
    Scene s = integratedScene(v, rule);
    SECTION("opacity 1 everywhere") {
      s.defaultTransferFunction.opacity = {{0, 1}};
      for (double step : {1e-6, 1e-3, 1.0, 1e6}) {
        s.render.step = step;
        s.render.width = s.render.height = 12;
        const Image image = render(v, s, 1);
        CHECK(allFinite(image));
        if (step < 1e3) CHECK(litPixels(image) > 50);
      }
    }
    SECTION("values at float's limits, shaded") {
      const float big = std::numeric_limits<float>::max();
      const Volume limits =
          floatVolume({9, 8, 7}, [&](int x, int y, int z) { return ((x + y + z) % 2 ? big : -big); });
      Scene t = sceneFor(limits, 0.5);
      t.render.boundary = rule;
      t.render.classification = RenderSettings::Classification::Preintegrated;
      t.render.shading = true;
      const Image image = render(limits, t);
      CHECK(allFinite(image));
      CHECK(litPixels(image) > 0);
    }
    SECTION("a camera inside the volume") {
      s.camera = Camera{{11, 9.5, 8.5}, {30, 9.5, 8.5}, {0, 0, 1}, 90};
      CHECK(allFinite(render(v, s)));
    }
  }
}
