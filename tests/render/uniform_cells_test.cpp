// The exact rule's shortcuts: a voxel cell taken as one table (its bit in uniformCornerCells) and a
// leaf taken as one table give every sample the table the full rule gives it, also where a cell's
// corners share a table and a segment between theirs in the hierarchy takes another (or none); and
// every sample the rule gives a shown segment lies where Embree finds it: in a brick of it (with the
// reach bricks of the segments between corners) whose leaf's span holds the sample.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <vector>

#include "render/grids/segment_volume.h"
#include "render/segment_rule.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

namespace {

// The sample at fraction u of the cell at block index `at`: its position in the block and value.
struct CellSample {
  std::array<float, 3> q;
  float f;
};
CellSample sampleIn(const BrickPool& pool, const float* block, const std::array<int, 3>& at,
                    const std::array<float, 3>& u) {
  const int side = pool.blockSide();
  float f = 0;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    const float w = (dx ? u[0] : 1 - u[0]) * (dy ? u[1] : 1 - u[1]) * (dz ? u[2] : 1 - u[2]);
    f += w * block[(at[0] + dx) + side * ((at[1] + dy) + side * (at[2] + dz))];
  }
  return {{float(at[0]) + u[0], float(at[1]) + u[1], float(at[2]) + u[2]}, f};
}

// manyBumps at 0.2 % persistence: about 1500 segments, a hierarchy of some depth.
struct ManySegments {
  Volume v = manyBumps();
  Segmented seg;
  SegmentHierarchy h;
  ManySegments() {
    Scene scene = sceneFor(v);
    scene.persistence = 0.002;
    scene.relative = true;
    seg = segment(v, scene);
    h = segmentHierarchy(seg.segmentation);
  }
};

}  // namespace

TEST_CASE("a cell or leaf the exact rule takes as one table gives every sample that table", "[render][saddle]") {
  const ManySegments many;
  const Volume& v = many.v;
  const Segmented& seg = many.seg;
  const SegmentHierarchy& h = many.h;
  const size_t segments = seg.segmentation.segments.size();
  REQUIRE(segments > 8);
  BrickPool pool = SegmentVolume(v, seg.segmentation, std::vector<char>(segments, 1), 1, true).bricks(v);
  addCornerLabels(pool, seg.segmentation.voxelSegment);
  REQUIRE(pool.bytes8.empty());
  const std::vector<uint64_t> none(pool.leaves.size() * kUniformWords, 0);  // the full rule everywhere
  // A segment and its grandparent in one table, its parent in another; every third depth hidden;
  // one table for all but the deepest segment's parent, hidden.
  const uint32_t deepest = uint32_t(std::max_element(h.depth.begin(), h.depth.end()) - h.depth.begin());
  REQUIRE(h.depth[deepest] >= 2);
  std::vector<uint32_t> byParity(segments), hiddenBetween(segments), oneHidden(segments, 0);
  for (uint32_t s = 0; s < segments; ++s) {
    byParity[s] = h.depth[s] % 2;
    hiddenBetween[s] = h.depth[s] % 3 == 1 ? kNoTable : 0;
  }
  oneHidden[h.parent[deepest]] = kNoTable;
  for (const auto* tableOfSegment : {&byParity, &hiddenBetween, &oneHidden}) {
    INFO((tableOfSegment == &byParity        ? "tables by depth parity"
          : tableOfSegment == &hiddenBetween ? "every third depth hidden"
                                             : "one segment between others hidden"));
    const UniformCells uniform = uniformCornerCells(pool, h, *tableOfSegment);
    REQUIRE(uniform.bits.size() == none.size());
    REQUIRE(uniform.tableOfLeaf.size() == pool.leaves.size());
    const int first = pool.border - 1;
    int64_t between = 0, oneTableLeaves = 0, wrong = 0;
    for (uint32_t leaf = 0; leaf < pool.leaves.size(); ++leaf) {
      const float* block = pool.values.data() + int64_t(leaf) * pool.blockSize();
      const uint32_t* labels = pool.cornerLabels.data() + size_t(leaf) * kCornerBlockSize;
      oneTableLeaves += uniform.tableOfLeaf[leaf] != kMixedLeaf;
      for (int z = 0; z < kCornerCells; ++z)
        for (int y = 0; y < kCornerCells; ++y)
          for (int x = 0; x < kCornerCells; ++x) {
            const int cell = x + kCornerCells * (y + kCornerCells * z);
            const bool one = uniform.bits[leaf * kUniformWords + size_t(cell >> 6)] >> (cell & 63) & 1;
            const uint32_t cornerTable = tableOf(*tableOfSegment, labels[x + kCornerBlockSide * (y + kCornerBlockSide * z)]);
            for (int n = 0; n < 27; ++n) {
              const std::array<float, 3> u{0.1f + 0.4f * float(n % 3), 0.1f + 0.4f * float(n / 3 % 3),
                                           0.1f + 0.4f * float(n / 9)};
              const CellSample s = sampleIn(pool, block, {x + first, y + first, z + first}, u);
              const uint32_t full = tableOf(*tableOfSegment, exactSegment(pool, h, none.data(), leaf, block, s.q, s.f));
              const uint32_t shortcut =
                  tableOf(*tableOfSegment, exactSegment(pool, h, uniform.bits.data(), leaf, block, s.q, s.f));
              wrong += shortcut != full;
              wrong += uniform.tableOfLeaf[leaf] != kMixedLeaf && full != uniform.tableOfLeaf[leaf];
              // A sample whose table no corner of its cell has: what a check of the corners alone misses.
              bool atCorner = false;
              for (int k = 0; k < 8; ++k)
                atCorner |= tableOf(*tableOfSegment, labels[(x + (k & 1)) + kCornerBlockSide * ((y + (k >> 1 & 1)) +
                                                           kCornerBlockSide * (z + (k >> 2)))]) == full;
              between += !atCorner;
              wrong += one && full != cornerTable;
            }
          }
    }
    INFO(between << " samples take a table no corner of their cell has; " << oneTableLeaves << " leaves of one table");
    CHECK(between > 0);
    if (tableOfSegment == &oneHidden) CHECK(oneTableLeaves > 0);
    CHECK(wrong == 0);
  }
}

TEST_CASE("every sample the exact rule gives a shown segment lies in a brick of it, as the exact bounds widen it", "[render][saddle]") {
  const ManySegments many;
  const Segmentation& segmentation = many.seg.segmentation;
  const size_t segments = segmentation.segments.size();
  int64_t outside = 0, checked = 0;
  for (uint32_t shown = 0; shown < segments; shown += 37) {
    std::vector<char> built(segments, 0);
    built[shown] = 1;
    BrickPool pool = SegmentVolume(many.v, segmentation, built, 1, true).bricks(many.v);
    addCornerLabels(pool, segmentation.voxelSegment);
    addReachBricks(pool, many.h, built);
    const std::vector<uint64_t> full(pool.leaves.size() * kUniformWords, 0);
    const int first = pool.border - 1;
    for (uint32_t leaf = 0; leaf < pool.leaves.size(); ++leaf) {
      const float* block = pool.values.data() + int64_t(leaf) * pool.blockSize();
      const std::array<int32_t, 3>& o = pool.leaves[leaf].origin;
      for (int z = 0; z < kCornerCells; ++z)
        for (int y = 0; y < kCornerCells; ++y)
          for (int x = 0; x < kCornerCells; ++x)
            for (int n = 0; n < 27; ++n) {
              const std::array<float, 3> u{0.05f + 0.45f * float(n % 3), 0.05f + 0.45f * float(n / 3 % 3),
                                           0.05f + 0.45f * float(n / 9)};
              const CellSample s = sampleIn(pool, block, {x + first, y + first, z + first}, u);
              // Only samples whose nearest voxel lies in this leaf are its.
              const std::array<float, 3> p{float(o[0]) + s.q[0] - float(pool.border), float(o[1]) + s.q[1] - float(pool.border),
                                           float(o[2]) + s.q[2] - float(pool.border)};
              bool own = true;
              for (int a = 0; a < 3; ++a) own &= p[a] >= float(o[a]) - 0.5f && p[a] < float(o[a]) + 7.5f;
              if (!own || exactSegment(pool, many.h, full.data(), leaf, block, s.q, s.f) != shown) continue;
              ++checked;
              // Found where a ray through the sample crosses a brick of it (widened as the exact bounds
              // widen it) whose leaf's span (the leaf a voxel wider) holds the sample.
              bool found = false;
              for (const Brick& b : pool.bricks) {
                if (b.segment != shown) continue;
                const Box3 box = b.box.widened(kExactReach);
                const std::array<int32_t, 3>& l = pool.leaves[b.leaf].origin;
                bool in = s.f >= b.lo && s.f <= b.hi;
                for (int a = 0; a < 3; ++a)
                  in &= p[a] >= box.lo[a] && p[a] <= box.hi[a] && p[a] >= float(l[a]) - 1.5f && p[a] <= float(l[a]) + 8.5f;
                found |= in;
              }
              if (!found) {
                ++outside;
                if (outside < 5)
                  WARN("segment " << shown << ": the sample at " << p[0] << " " << p[1] << " " << p[2] << " (value " << s.f
                                  << ") is in no brick of it");
              }
            }
    }
  }
  INFO(checked << " samples of the shown segments checked");
  CHECK(checked > 1000);
  CHECK(outside == 0);
}
