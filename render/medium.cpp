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

// Adds `t` to the candidate tables unless it is none or in already.
void addTable(std::vector<uint32_t>& tables, uint32_t t) {
  if (t != kNoTable && std::find(tables.begin(), tables.end(), t) == tables.end()) tables.push_back(t);
}

// The tables a point of region r of a mixed leaf can take under the scene's rule.
void regionTables(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment, const SegmentHierarchy* h,
                  size_t leaf, const std::array<int, 3>& r, size_t tableCount, std::vector<uint32_t>& segments,
                  std::vector<uint32_t>& tables) {
  tables.clear();
  segments.clear();
  auto addSegment = [&](uint32_t s) {
    if (s != kNoSegment && std::find(segments.begin(), segments.end(), s) == segments.end()) segments.push_back(s);
  };
  if (!h) {
    for (int z = r[2]; z < r[2] + kRegionSide; ++z)
      for (int y = r[1]; y < r[1] + kRegionSide; ++y)
        for (int x = r[0]; x < r[0] + kRegionSide; ++x) addSegment(pool.label(uint32_t(leaf), x, y, z));
    for (const uint32_t s : segments) addTable(tables, tableOfSegment[s]);
    return;
  }
  // The corners of its cells: voxels from one before the region to one after (corner-label block
  // index = voxel + 1).
  const uint32_t* labels = pool.cornerLabels.data() + leaf * kCornerBlockSize;
  for (int z = r[2]; z <= r[2] + kRegionSide + 1; ++z)
    for (int y = r[1]; y <= r[1] + kRegionSide + 1; ++y)
      for (int x = r[0]; x <= r[0] + kRegionSide + 1; ++x)
        addSegment(labels[x + kCornerBlockSide * (y + kCornerBlockSide * z)]);
  if (!forSpanningSegments(*h, segments, [&](uint32_t s) { addTable(tables, tableOfSegment[s]); })) {
    tables.clear();
    for (size_t t = 0; t < tableCount; ++t) tables.push_back(uint32_t(t));
  }
}

}  // namespace

MediumPoint mediumAt(const Medium& m, const Vec3& p) {
  const BrickPool& pool = *m.pool;
  return pool.bytes8.empty() ? mediumAt(m, p, pool.values.data()) : mediumAt(m, p, pool.bytes8.data());
}

RegionBounds regionBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment,
                          const std::vector<uint32_t>& tableOfLeaf, const std::vector<TransferTable>& tables,
                          const SegmentHierarchy* hierarchy, const std::vector<uint64_t>& visibleCells) {
  RegionBounds out;
  out.majorant.assign(pool.leaves.size() * kRegionsPerLeaf, 0.0f);
  out.box.assign(out.majorant.size(), kNoRegionBox);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t leaf) {
    const uint32_t one = tableOfLeaf[leaf];
    const uint64_t* bits = visibleCells.data() + leaf * kUniformWords;
    if (one == kNoTable || std::all_of(bits, bits + kUniformWords, [](uint64_t w) { return w == 0; })) return;
    std::array<float, kVoxelCells> cellLo, cellHi;
    voxelCellRanges(pool, leaf, false, cellLo, cellHi);
    std::vector<uint32_t> segments, candidates{one};
    for (int i = 0; i < kRegionsPerLeaf; ++i) {
      const std::array<int, 3> r = regionOffset(i);
      // The visible ones of the cells its points can lie in (r + 0 .. r + kRegionSide per axis):
      // their box, and the range of their values.
      std::array<int, 3> lo{kRegionSide, kRegionSide, kRegionSide}, hi{-1, -1, -1};
      float valueLo = INFINITY, valueHi = -INFINITY;
      for (int z = 0; z <= kRegionSide; ++z)
        for (int y = 0; y <= kRegionSide; ++y)
          for (int x = 0; x <= kRegionSide; ++x) {
            const int c = (r[0] + x) + kCornerCells * ((r[1] + y) + kCornerCells * (r[2] + z));
            if (!(bits[c >> 6] >> (c & 63) & 1)) continue;
            lo = {std::min(lo[0], x), std::min(lo[1], y), std::min(lo[2], z)};
            hi = {std::max(hi[0], x), std::max(hi[1], y), std::max(hi[2], z)};
            valueLo = std::min(valueLo, cellLo[size_t(c)]), valueHi = std::max(valueHi, cellHi[size_t(c)]);
          }
      if (hi[0] < 0) continue;
      if (one == kMixedLeaf) regionTables(pool, tableOfSegment, hierarchy, leaf, r, tables.size(), segments, candidates);
      float most = 0;
      for (const uint32_t t : candidates) most = std::max(most, tables[t].maxOpacityOver(valueLo, valueHi));
      if (!(most > 0)) continue;
      const size_t region = leaf * kRegionsPerLeaf + size_t(i);
      out.majorant[region] = extinctionPerVoxel(most);
      uint32_t box = 0;
      for (int a = 0; a < 3; ++a) box |= uint32_t(lo[a]) << (6 * a) | uint32_t(hi[a]) << (6 * a + 3);
      out.box[region] = box;
    }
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
