// The medium at a point and its majorants per leaf.
#include "render/medium.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "render/ray_sample.h"
#include "render/visible_cells.h"

namespace topovol {

float extinctionPerVoxel(float alpha) {
  constexpr double kMostOpacity = 1 - 1e-6;
  return float(-std::log1p(-std::min(double(alpha), kMostOpacity)));
}

namespace {

template <class T> MediumPoint mediumAt(const Medium& m, const Vec3& p, const T* blocks) {
  const BrickPool& pool = *m.pool;
  march::PointRead read = march::locatePoint(pool, p);
  if (read.leaf < 0) return {};
  if (!m.visibleCells.empty() &&
      !mayBeVisible(m.visibleCells.data() + int64_t(read.leaf) * kUniformWords, pool.border, read.q[0], read.q[1], read.q[2]))
    return {};
  read.value = march::pointValue(pool, read, blocks);
  uint32_t table = (*m.tableOfLeaf)[read.leaf];
  if (table == kMixedLeaf) {
    const uint32_t segment =
        m.hierarchy ? exactSegment(pool, *m.hierarchy, m.uniformCorners->data(), uint32_t(read.leaf),
                                   blocks + int64_t(read.leaf) * pool.blockSize(), read.q, read.value)
                    : nearestVoxelSegment(pool, uint32_t(read.leaf), nearestVoxel(pool, p));
    table = tableOf(*m.tableOfSegment, segment);
  }
  if (table == kNoTable) return {};
  const Rgba c = (*m.tables)[table].lookup(read.value);
  if (!(c.alpha > 0)) return {};
  return {float(extinctionPerVoxel(c.alpha) * m.perWorldUnit), c.rgb, table};
}

// A table a point of a voxel cell can take, and the range of the values it can have there.
struct CellTable {
  uint32_t table;
  float lo, hi;
};

// Calls add(table, lo, hi) for each table a point of voxel cell (x, y, z) of mixed leaf `leaf`
// (`block` its values; lo, hi: the range of the cell's corners) can take under the scene's rule,
// with the values it can have there: with the nearest-voxel rule, its corners' in the leaf over
// the cell's range; with exact boundaries (h) the cell's one table where it is uniform, each side
// of the node where two segments meet, else the tables of the segments between its corners'.
template <class T, class Add>
void mixedCellTables(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment, const SegmentHierarchy* h,
                     const uint64_t* uniform, size_t leaf, const T* block, const std::array<int, 3>& cell, float lo,
                     float hi, size_t tableCount, std::vector<uint32_t>& segments, Add&& add) {
  if (!h) {
    for (int k = 0; k < 8; ++k) {
      auto in = [&](int a, int bit) { return std::clamp(cell[a] - 1 + (k >> bit & 1), 0, kBrickSide - 1); };
      add(tableOf(tableOfSegment, pool.label(uint32_t(leaf), in(0, 0), in(1, 1), in(2, 2))), lo, hi);
    }
    return;
  }
  CellRule rule;
  makeCellRule(pool, *h, uniform, uint32_t(leaf), block, cornerCellPosition(pool, cell), rule);
  if (rule.kind == CellRule::Kind::One) return add(tableOf(tableOfSegment, rule.segment), lo, hi);
  if (rule.kind == CellRule::Kind::Node) {  // the child above its node, or below it
    const float node = rule.node;
    add(tableOf(tableOfSegment, rule.segment), rule.childAbove ? node : lo, rule.childAbove ? hi : node);
    return add(tableOf(tableOfSegment, rule.other), rule.childAbove ? lo : node, rule.childAbove ? node : hi);
  }
  segments.clear();
  for (const uint32_t s : rule.labels)
    if (s != kNoSegment && std::find(segments.begin(), segments.end(), s) == segments.end()) segments.push_back(s);
  if (!forSpanningSegments(*h, segments, [&](uint32_t s) { add(tableOfSegment[s], lo, hi); }))
    for (size_t t = 0; t < tableCount; ++t) add(uint32_t(t), lo, hi);
}

// mediumBounds for one leaf: its cells' bits, and its regions' majorants and boxes.
template <class T>
void leafBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment, uint32_t one,
                const std::vector<TransferTable>& tables, const SegmentHierarchy* h, const uint64_t* uniform,
                size_t leaf, const T* block, uint64_t* bits, float* majorant, uint32_t* regionBox) {
  std::array<float, kVoxelCells> cellLo, cellHi;
  voxelCellRanges(pool, leaf, false, cellLo, cellHi);
  // Per cell, the tables that can show something there, over the values they can have there.
  std::vector<CellTable> visible;
  std::array<uint32_t, kVoxelCells + 1> first;
  std::vector<uint32_t> segments;
  for (int z = 0, i = 0; z < kCornerCells; ++z)
    for (int y = 0; y < kCornerCells; ++y)
      for (int x = 0; x < kCornerCells; ++x, ++i) {
        first[size_t(i)] = uint32_t(visible.size());
        auto add = [&](uint32_t t, float lo, float hi) {
          if (t != kNoTable && !(lo > hi) && !tables[t].transparentOver(lo, hi)) visible.push_back({t, lo, hi});
        };
        const float lo = cellLo[size_t(i)], hi = cellHi[size_t(i)];
        if (one != kMixedLeaf)
          add(one, lo, hi);
        else
          mixedCellTables(pool, tableOfSegment, h, uniform, leaf, block, {x, y, z}, lo, hi, tables.size(), segments,
                          add);
        if (first[size_t(i)] != visible.size()) bits[i >> 6] |= uint64_t{1} << (i & 63);
      }
  first[kVoxelCells] = uint32_t(visible.size());
  if (visible.empty()) return;
  std::vector<CellTable> ranges;  // a region's: per table, the range over its visible cells
  for (int i = 0; i < kRegionsPerLeaf; ++i) {
    const std::array<int, 3> r = regionOffset(i);
    // The visible ones of the cells its points can lie in (r + 0 .. r + kRegionSide per axis).
    std::array<int, 3> lo{kRegionSide, kRegionSide, kRegionSide}, hi{-1, -1, -1};
    ranges.clear();
    for (int z = 0; z <= kRegionSide; ++z)
      for (int y = 0; y <= kRegionSide; ++y)
        for (int x = 0; x <= kRegionSide; ++x) {
          const size_t c = size_t((r[0] + x) + kCornerCells * ((r[1] + y) + kCornerCells * (r[2] + z)));
          if (first[c] == first[c + 1]) continue;
          lo = {std::min(lo[0], x), std::min(lo[1], y), std::min(lo[2], z)};
          hi = {std::max(hi[0], x), std::max(hi[1], y), std::max(hi[2], z)};
          for (uint32_t k = first[c]; k < first[c + 1]; ++k) {
            const CellTable& v = visible[k];
            auto e = std::find_if(ranges.begin(), ranges.end(), [&](const CellTable& w) { return w.table == v.table; });
            if (e == ranges.end())
              ranges.push_back(v);
            else
              e->lo = std::min(e->lo, v.lo), e->hi = std::max(e->hi, v.hi);
          }
        }
    float most = 0;
    for (const CellTable& e : ranges) most = std::max(most, tables[e.table].maxOpacityOver(e.lo, e.hi));
    if (!(most > 0)) continue;
    majorant[i] = extinctionPerVoxel(most);
    uint32_t box = 0;
    for (int a = 0; a < 3; ++a) box |= uint32_t(lo[a]) << (6 * a) | uint32_t(hi[a]) << (6 * a + 3);
    regionBox[i] = box;
  }
}

}  // namespace

MediumPoint mediumAt(const Medium& m, const Vec3& p) {
  const BrickPool& pool = *m.pool;
  return pool.bytes8.empty() ? mediumAt(m, p, pool.values.data()) : mediumAt(m, p, pool.bytes8.data());
}

MediumBounds mediumBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment,
                          const std::vector<uint32_t>& tableOfLeaf, const std::vector<TransferTable>& tables,
                          const SegmentHierarchy* hierarchy, const std::vector<uint64_t>* uniformCorners) {
  MediumBounds out;
  out.visibleCells.assign(pool.leaves.size() * kUniformWords, 0);
  out.majorant.assign(pool.leaves.size() * kRegionsPerLeaf, 0.0f);
  out.box.assign(out.majorant.size(), kNoRegionBox);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t leaf) {
    const uint32_t one = tableOfLeaf[leaf];
    if (one == kNoTable) return;
    const uint64_t* uniform = hierarchy ? uniformCorners->data() : nullptr;  // (of every leaf)
    auto run = [&](const auto* values) {
      leafBounds(pool, tableOfSegment, one, tables, hierarchy, uniform, leaf, values + int64_t(leaf) * pool.blockSize(),
                 out.visibleCells.data() + leaf * kUniformWords, out.majorant.data() + leaf * kRegionsPerLeaf,
                 out.box.data() + leaf * kRegionsPerLeaf);
    };
    if (pool.bytes8.empty())
      run(pool.values.data());
    else
      run(pool.bytes8.data());
  });
  return out;
}

std::vector<uint8_t> regionDistances(const BrickPool& pool, const std::vector<float>& majorant) {
  const std::array<int64_t, 3> n = regionGrid(pool);
  std::vector<uint8_t> d(size_t(n[0] * n[1] * n[2]), uint8_t(kMostRegionDistance));
  for (size_t region = 0; region < majorant.size(); ++region) {
    if (!(majorant[region] > 0)) continue;
    const std::array<int32_t, 3>& o = pool.leaves[region / kRegionsPerLeaf].origin;
    const std::array<int, 3> r = regionOffset(int(region % kRegionsPerLeaf));
    d[size_t((o[0] + r[0]) / kRegionSide + n[0] * ((o[1] + r[1]) / kRegionSide + n[1] * ((o[2] + r[2]) / kRegionSide)))] = 0;
  }
  // The Chebyshev distance axis by axis: after the pass along axis a, each holds the least over
  // the regions of its line within reach of max(distance along a, their value).
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t stride = axis == 0 ? 1 : axis == 1 ? n[0] : n[0] * n[1], length = n[axis];
    const int64_t lines = int64_t(d.size()) / length;
    tbb::parallel_for(int64_t{0}, lines, [&](int64_t line) {
      const int64_t first = (line / stride) * stride * length + line % stride;
      std::vector<uint8_t> in(static_cast<size_t>(length));
      for (int64_t k = 0; k < length; ++k) in[size_t(k)] = d[size_t(first + k * stride)];
      for (int64_t k = 0; k < length; ++k) {
        int best = in[size_t(k)];
        for (int64_t j = std::max<int64_t>(0, k - best + 1); j < std::min(length, k + best); ++j)
          best = std::min(best, std::max(int(std::abs(j - k)), int(in[size_t(j)])));
        d[size_t(first + k * stride)] = uint8_t(best);
      }
    });
  }
  return d;
}

}  // namespace topovol
