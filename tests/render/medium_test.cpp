// The path tracer's majorants: each region's bounds the extinction at every point whose nearest
// voxel lies in it, and its box holds every visible one, under both boundary rules, with some
// segments hidden; regions of a leaf that only hidden segments can reach have none, though the leaf
// holds a shown segment; and the voxel cells' bits change no point, also either side of a node
// where a shown segment rises from a hidden one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "render/grids/segment_volume.h"
#include "render/medium.h"
#include "render/visible_cells.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

TEST_CASE("a region's majorant bounds the extinction wherever its points' nearest voxel lies in it",
          "[render][path]") {
  const Volume v = manyBumps();
  Scene scene = sceneFor(v);
  scene.persistence = 0.002;
  scene.relative = true;
  const Segmented seg = segment(v, scene);
  const size_t segments = seg.segmentation.segments.size();
  INFO(segments << " segments");
  REQUIRE(segments > 8);
  const SegmentHierarchy hierarchy = segmentHierarchy(seg.segmentation);
  const auto range = valueRange(v);
  // Shown: the thin segments (under 8 voxels, some with none: the exact rule gives them to points
  // between voxels of their neighbours in the tree) and two in three others, alternating between
  // two tables.
  std::vector<int64_t> voxels(segments, 0);
  for (const uint32_t s : seg.segmentation.voxelSegment) ++voxels[s];
  std::vector<uint32_t> tableOfSegment(segments);
  for (uint32_t s = 0; s < segments; ++s) tableOfSegment[s] = voxels[s] < 8 || s % 3 != 0 ? s % 2 : kNoTable;
  // Narrow tents, whose greatest opacity over a range depends on every value in it: one at a
  // quantile of the field, one just above the node where the largest shown segment of the other
  // table rises from a hidden parent, so that next to that node only points above it can be seen.
  uint32_t above = kNoSegment;
  for (uint32_t s = 0; s < segments; ++s) {
    const uint32_t parent = hierarchy.parent[s];
    if (tableOfSegment[s] == 1 && parent != kNoParent && tableOfSegment[parent] == kNoTable &&
        hierarchy.range[s][0] >= hierarchy.saddle[s] && (above == kNoSegment || voxels[s] > voxels[above]))
      above = s;
  }
  REQUIRE(above != kNoSegment);
  std::vector<float> sorted(v.data<float>(), v.data<float>() + v.voxelCount());
  std::sort(sorted.begin(), sorted.end());
  const double width = 0.02 * (range[1] - range[0]);
  auto tent = [&](double from) {
    TransferFunction tf = ramp(range[0], range[1], 1);
    tf.opacity = {{from, 0}, {from + width, 1}, {from + 2 * width, 0}};
    return TransferTable(tf, range[0], range[1], 1);
  };
  const std::vector<TransferTable> tables{tent(sorted[size_t(0.6 * double(sorted.size()))] - width),
                                          tent(hierarchy.saddle[above] + 0.1 * width)};
  std::vector<char> shown(segments);
  for (uint32_t s = 0; s < segments; ++s) shown[s] = tableOfSegment[s] != kNoTable;
  for (const bool exact : {false, true}) {
    INFO((exact ? "exact" : "voxel") << " rule");
    BrickPool pool = SegmentVolume(v, seg.segmentation, shown, 1, exact).bricks(v);
    if (exact) addCornerLabels(pool, seg.segmentation.voxelSegment);
    const std::vector<uint64_t> uniform =
        exact ? uniformCornerCells(pool, hierarchy, tableOfSegment).bits : std::vector<uint64_t>{};
    const std::vector<uint32_t> tableOfLeaf(pool.leaves.size(), kMixedLeaf);  // the rule at every point
    Medium m;
    m.pool = &pool;
    m.tableOfSegment = &tableOfSegment;
    m.tableOfLeaf = &tableOfLeaf;
    m.hierarchy = exact ? &hierarchy : nullptr;
    m.uniformCorners = &uniform;
    m.tables = &tables;
    MediumBounds bounds = mediumBounds(pool, tableOfSegment, tableOfLeaf, tables, m.hierarchy, &uniform);
    m.visibleCells = std::move(bounds.visibleCells);
    m.majorant = std::move(bounds.majorant);
    m.regionBox = std::move(bounds.box);
    REQUIRE(m.majorant.size() == pool.leaves.size() * kRegionsPerLeaf);
    // Regions with no majorant in leaves with one: what finer regions than leaves are for.
    int emptyInLit = 0, lit = 0;
    for (size_t leaf = 0; leaf < pool.leaves.size(); ++leaf) {
      const float* r = m.majorant.data() + leaf * kRegionsPerLeaf;
      const int nonzero = int(std::count_if(r, r + kRegionsPerLeaf, [](float x) { return x > 0; }));
      lit += nonzero > 0;
      if (nonzero > 0) emptyInLit += kRegionsPerLeaf - nonzero;
    }
    CHECK(lit > 0);
    CHECK(emptyInLit > 0);
    uint64_t state = 7;
    auto uniformDraw = [&] {
      return double((state = state * 6364136223846793005u + 1442695040888963407u) >> 11) / double(1ull << 53);
    };
    // Each region's distance to the nearest with a majorant, against a search of them all.
    const std::vector<uint8_t> distance = regionDistances(pool, m.majorant);
    const std::array<int64_t, 3> grid = regionGrid(pool);
    std::vector<std::array<int64_t, 3>> withMajorant;
    for (size_t region = 0; region < m.majorant.size(); ++region)
      if (m.majorant[region] > 0) {
        const std::array<int32_t, 3>& o = pool.leaves[region / kRegionsPerLeaf].origin;
        const int64_t i = int64_t(region % kRegionsPerLeaf);
        withMajorant.push_back({o[0] / kRegionSide + i % kRegionsPerAxis, o[1] / kRegionSide + i / kRegionsPerAxis % kRegionsPerAxis,
                                o[2] / kRegionSide + i / (kRegionsPerAxis * kRegionsPerAxis)});
      }
    REQUIRE(distance.size() == size_t(grid[0] * grid[1] * grid[2]));
    std::array<int, kMostRegionDistance + 1> seen{};
    for (int64_t z = 0; z < grid[2]; ++z)
      for (int64_t y = 0; y < grid[1]; ++y)
        for (int64_t x = 0; x < grid[0]; ++x) {
          int64_t nearest = kMostRegionDistance;
          for (const auto& w : withMajorant)
            nearest = std::min(nearest, std::max({std::abs(w[0] - x), std::abs(w[1] - y), std::abs(w[2] - z)}));
          const int got = distance[size_t(x + grid[0] * (y + grid[1] * z))];
          ++seen[size_t(got)];
          if (got != nearest) FAIL("region " << x << ", " << y << ", " << z << ": distance " << got << ", not " << nearest);
        }
    CHECK(seen[0] > 0);
    CHECK(seen[2] + seen[3] > 0);  // (regions a walk skips from)
    // The cells' bits skip reading points without changing what a point holds, in cells of one
    // table and, with exact boundaries, in cells whose corners hold a segment and its parent,
    // clear where the side of their node a shown one takes is transparent (mediumBounds).
    Medium unskipped = m;
    unskipped.visibleCells.clear();
    int clear = 0, clearAtNode = 0;
    std::vector<Box3> nodeCells;  // cells whose corners hold a segment and its parent of another table
    for (size_t leaf = 0; leaf < pool.leaves.size(); ++leaf)
      for (int i = 0; i < kVoxelCells; ++i) {
        clear += !(m.visibleCells[leaf * kUniformWords + size_t(i >> 6)] >> (i & 63) & 1);
        if (!exact) continue;
        const std::array<int, 3> corner{i % kCornerCells, i / kCornerCells % kCornerCells, i / (kCornerCells * kCornerCells)};
        CellRule rule;
        makeCellRule(pool, hierarchy, uniform.data(), uint32_t(leaf), pool.values.data() + leaf * size_t(pool.blockSize()),
                     cornerCellPosition(pool, corner), rule);
        if (rule.kind != CellRule::Kind::Node || tableOfSegment[rule.segment] == tableOfSegment[rule.other]) continue;
        nodeCells.push_back(cornerCellBox(pool.leaves[leaf].origin, corner[0], corner[1], corner[2]));
        clearAtNode += !(m.visibleCells[leaf * kUniformWords + size_t(i >> 6)] >> (i & 63) & 1);
      }
    CHECK(clear > 0);
    if (exact) CHECK(clearAtNode > 0);
    int visible = 0;
    auto check = [&](const Vec3& p) {
      const MediumPoint at = mediumAt(m, p), read = mediumAt(unskipped, p);
      if (at.sigma != read.sigma || at.table != read.table)
        FAIL("a cell's bit changes the point at " << p[0] << ", " << p[1] << ", " << p[2] << ": " << at.sigma
                                                  << " against " << read.sigma);
      if (!(at.sigma > 0)) return;
      ++visible;
      const std::array<int64_t, 3> voxel = nearestVoxel(pool, p);
      const int32_t leaf = leafOf(pool, voxel);
      REQUIRE(leaf >= 0);
      const int64_t i = (voxel[0] & 7) / kRegionSide +
                        kRegionsPerAxis * ((voxel[1] & 7) / kRegionSide + kRegionsPerAxis * ((voxel[2] & 7) / kRegionSide));
      const float majorant = m.majorant[size_t(leaf) * kRegionsPerLeaf + size_t(i)];
      if (!(at.sigma <= majorant * (1 + 1e-6f)))
        FAIL("extinction " << at.sigma << " above its region's majorant " << majorant << " at " << p[0] << ", "
                           << p[1] << ", " << p[2]);
      // Tracking runs only in the region's box: every visible point lies in it.
      const uint32_t box = m.regionBox[size_t(leaf) * kRegionsPerLeaf + size_t(i)];
      REQUIRE(box != kNoRegionBox);
      Vec3 lo, hi;
      regionBoxBounds(box, {voxel[0] / kRegionSide * kRegionSide, voxel[1] / kRegionSide * kRegionSide, voxel[2] / kRegionSide * kRegionSide}, lo, hi);
      for (int a = 0; a < 3; ++a)
        if (!(p[a] >= lo[a] && p[a] <= hi[a]))
          FAIL("a visible point at " << p[0] << ", " << p[1] << ", " << p[2] << " outside its region's box on axis " << a);
    };
    for (int n = 0; n < 300000; ++n) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = -0.5 + uniformDraw() * double(v.dims[a]);
      check(p);
    }
    // And points in cells at a node, either side of its isosurface.
    INFO(nodeCells.size() << " cells at a node");
    for (size_t c = 0; c < nodeCells.size(); c += 1 + nodeCells.size() / 4000)
      for (int n = 0; n < 64; ++n) {
        Vec3 p;
        for (int a = 0; a < 3; ++a)
          p[a] = std::clamp(double(nodeCells[c].lo[a]) + uniformDraw(), -0.5, double(v.dims[a]) - 0.5);
        check(p);
      }
    INFO(visible << " visible points");
    CHECK(visible > 1000);
  }
}
