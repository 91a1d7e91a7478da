// The SIMD sample batches against the per-sample loop: under every instruction set this machine
// runs (each forced in turn), the image is the same bits as with batches off, for byte and float
// blocks, both boundary rules, shading with whole and fractional specular powers, hidden segments,
// two tables (one reaching opacity 1), steps from a third of a voxel to several, skipping on and
// off; and on real scans as shipped.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "render/sample_batch.h"
#include "render/segment_rule.h"
#include "render/visible_cells.h"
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

// What stepRun gives, sample by sample as SampleRun says: the samples up to the first outside the
// run (past its end, outside its leaf's block) or in a leaf that is missing or of another table.
march::RunSamples stepOneByOne(const march::SampleRun& run) {
  march::RunSamples out;
  out.count = 0, out.visible = 0;
  for (int j = 0; j < march::kBatchSamples; ++j) {
    const double t = (double(run.k + j) + run.offset) * run.step;
    if (!(t < run.end)) break;
    std::array<float, 3> q;
    std::array<int64_t, 3> c;
    bool inBlock = true;
    for (int a = 0; a < 3; ++a) {
      const double p = run.org[a] + t * run.d[a];
      const double v = std::clamp(std::floor(p + 1.5) - 1, 0.0, run.dims[a] - 1);
      c[a] = int64_t(v) / kBrickSide;
      q[a] = float(p - double(c[a] * kBrickSide - run.border));
      inBlock &= q[a] > float(run.reach - 1) && q[a] < float(run.side - 1 - run.reach);
    }
    if (!inBlock) break;
    const int32_t leaf = run.leafIndex[c[0] + run.leafDims[0] * (c[1] + run.leafDims[1] * c[2])];
    if (leaf < 0 || run.tableOfLeaf[leaf] != run.table) break;
    out.qx[j] = q[0], out.qy[j] = q[1], out.qz[j] = q[2], out.leaf[j] = leaf, out.count = j + 1;
    const bool visible =
        !run.visibleCells || mayBeVisible(run.visibleCells + int64_t(leaf) * kUniformWords, run.border, q[0], q[1], q[2]);
    out.visible |= uint32_t(visible) << j;
  }
  return out;
}

}  // namespace

TEST_CASE("a run's samples: positions, leaves and voxel cell bits as one by one, under every instruction set",
          "[render][simd]") {
  // Random runs through a volume of 3^3 leaves (some missing, two tables, random bits), from
  // outside it and inside, so that runs end at every cause and samples lie beyond its faces.
  std::mt19937 random(11);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(random); };
  std::vector<int32_t> leafIndex(27);
  std::vector<uint32_t> tableOfLeaf;
  for (int32_t& leaf : leafIndex) {
    leaf = random() % 6 == 0 ? -1 : int32_t(tableOfLeaf.size());
    if (leaf >= 0) tableOfLeaf.push_back(random() % 4 == 0 ? 1 : 0);
  }
  std::vector<uint64_t> bits(tableOfLeaf.size() * kUniformWords);
  for (uint64_t& word : bits) word = (uint64_t(random()) << 32 | random()) & (uint64_t(random()) << 32 | random());
  std::vector<std::string> targets = simdTargets();
  for (const std::string& target : targets) {
    setSimdTarget(target);
    INFO("target " << target);
    for (int i = 0; i < 4000; ++i) {
      march::SampleRun run;
      run.border = 1 + i % 2, run.side = kBrickSide + 2 * run.border, run.reach = i / 2 % 2;
      run.dims = {20, 19, 24};
      run.leafDims = {3, 3, 3};
      run.leafIndex = leafIndex.data(), run.tableOfLeaf = tableOfLeaf.data(), run.table = i / 4 % 2;
      run.visibleCells = i % 7 == 0 ? nullptr : bits.data();
      for (int a = 0; a < 3; ++a) run.org[a] = uniform(-2, 22), run.d[a] = uniform(-1, 1);
      run.offset = uniform(0, 1), run.step = uniform(0.05, 1.5), run.k = int64_t(random() % 5);
      run.end = uniform(0, 40);
      march::RunSamples out;
      march::stepRun(run, out);
      const march::RunSamples expected = stepOneByOne(run);
      REQUIRE(out.count == expected.count);
      CHECK(out.visible == expected.visible);
      for (int j = 0; j < out.count; ++j) {
        CHECK(out.leaf[j] == expected.leaf[j]);
        CHECK((out.qx[j] == expected.qx[j] && out.qy[j] == expected.qy[j] && out.qz[j] == expected.qz[j]));
      }
    }
  }
  setSimdTarget("");
}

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
