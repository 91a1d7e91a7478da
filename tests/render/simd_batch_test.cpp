// The SIMD sample batches against the per-sample loop: under every instruction set this machine
// runs (each forced in turn), the image is the same bits as with batches off, for byte and float
// blocks, both boundary rules, shading with whole and fractional specular powers, hidden segments,
// two tables (one reaching opacity 1), steps from a third of a voxel to several, skipping on and
// off; and on real scans as shipped.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/scene/scene_description.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

namespace {

// Renders under each target and with batches off; every image must equal the one with batches off.
void checkEveryTarget(const Volume& v, const Scene& s, int passes = 2) {
  setSimdTarget("none");
  const Image reference = render(v, s, passes, 2);
  for (const std::string& target : simdTargets()) {
    setSimdTarget(target);
    INFO("target " << target);
    const Image image = render(v, s, passes, 2);
    CHECK(differingPixels(image, reference) == 0);
    CHECK(image.rgb == reference.rgb);
  }
  setSimdTarget("");
}

Volume bytesOf(const Volume& v) {
  const auto range = valueRange(v);
  Volume out = makeVolume(v.dims, ScalarType::UInt8, "byte volume");
  for (int64_t i = 0; i < v.voxelCount(); ++i)
    out.data<uint8_t>()[i] = uint8_t(std::lround(255 * (v.data<float>()[i] - range[0]) / (range[1] - range[0])));
  return out;
}

}  // namespace

TEST_CASE("the machine runs at least the scalar target and one SIMD target", "[render][simd]") {
  const std::vector<std::string> targets = simdTargets();
  INFO("targets: " << targets.size());
  CHECK(targets.size() >= 2);
  CHECK_THROWS_AS(setSimdTarget("no such target"), std::invalid_argument);
  for (const std::string& target : targets) {
    setSimdTarget(target);
    CHECK(simdTarget() == target);
  }
  setSimdTarget("none");
  CHECK(simdTarget() == "none");
  setSimdTarget("");
  // (The best where it holds eight lanes of doubles, else the per-sample loop.)
  CHECK((simdTarget() == targets.front() || simdTarget() == "none"));
}

TEST_CASE("SIMD batches give the per-sample loop's bits under every instruction set", "[render][simd]") {
  std::vector<Volume> volumes;
  volumes.push_back(twoBumps());
  volumes.push_back(bytesOf(volumes[0]));
  for (const Volume* v : {&volumes[0], &volumes[1]}) {
    for (auto rule : {RenderSettings::Boundary::Exact, RenderSettings::Boundary::Voxel}) {
      for (bool twoTables : {false, true}) {
        Scene s = segmentedScene(*v);
        const auto range = valueRange(*v);
        s.defaultTransferFunction = ramp(range[0] + 0.2 * (range[1] - range[0]), range[1], 0.5);
        s.render.boundary = rule;
        if (twoTables) {
          const Segmented seg = segment(*v, s);
          const uint32_t peak = peakSegment(seg.segmentation);
          s.hidden = {peak};
          // (Up to opacity 1: the table's exact branch near it.)
          const double span = range[1] - range[0];
          SegmentGroup sharp{"sharp", {}, ramp(range[0] + 0.1 * span, range[0] + 0.4 * span, 1.0)};
          for (uint32_t id = 0; id < seg.segmentation.segments.size(); ++id)
            if (id != peak && id % 2) sharp.segments.push_back(id);
          s.groups = {sharp};
        }
        for (double step : {0.3, 1.0, 2.5}) {
          for (float shininess : {32.0f, 12.5f}) {
            s.render.step = step;
            s.render.shading = true;
            s.render.light.shininess = shininess;
            INFO("bytes " << (v != &volumes[0]) << ", rule " << int(rule) << ", two tables " << twoTables << ", step "
                          << step << ", shininess " << shininess);
            checkEveryTarget(*v, s);
          }
          s.render.shading = false;
          checkEveryTarget(*v, s);
          Scene off = s;
          off.render.skipping = false;
          checkEveryTarget(*v, off);
        }
      }
    }
  }
}

TEST_CASE("SIMD batches give the per-sample loop's bits on the bundled scenes", "[render][simd]") {
  for (const char* name : {"bonsai", "tooth"}) {
    Scene s = loadScene(std::string(TOPOVOL_SOURCE_DIR) + "/scenes/" + name + ".json",
                        {std::string(TOPOVOL_SHARED_DIR) + "/data"});
    s.render.width = 96, s.render.height = 80;
    const Volume v = loadSceneVolume(s);
    INFO(name);
    checkEveryTarget(v, s, 1);
  }
}
