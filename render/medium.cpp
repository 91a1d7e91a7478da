// The medium at a point and its majorants per leaf.
#include "render/medium.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "render/ray_sample.h"

namespace topovol {

float extinctionPerVoxel(float alpha) {
  constexpr double kMostOpacity = 1 - 1e-6;
  return float(-std::log1p(-std::min(double(alpha), kMostOpacity)));
}

namespace {

template <class T> MediumPoint mediumAt(const Medium& m, const Vec3& p, const T* blocks) {
  const BrickPool& pool = *m.pool;
  const march::PointRead read = march::readPoint(pool, p, blocks);
  if (read.leaf < 0) return {};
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

// The range of the values at the corners of the voxel cells a point of region r (its low voxel
// in the leaf per axis) can lie in: from one voxel before it to one after, whatever the border.
template <class T> std::array<float, 2> cornerRange(const BrickPool& pool, const T* block, const std::array<int, 3>& r) {
  const int side = pool.blockSide(), first = pool.border - 1;
  float lo = INFINITY, hi = -INFINITY;
  for (int z = r[2] + first; z <= r[2] + first + kRegionSide + 1; ++z)
    for (int y = r[1] + first; y <= r[1] + first + kRegionSide + 1; ++y)
      for (int x = r[0] + first; x <= r[0] + first + kRegionSide + 1; ++x) {
        const float v = float(block[x + side * (y + side * z)]);
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
  return {lo, hi};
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

std::vector<float> regionMajorants(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment,
                                   const std::vector<uint32_t>& tableOfLeaf, const std::vector<TransferTable>& tables,
                                   const SegmentHierarchy* hierarchy) {
  std::vector<float> out(pool.leaves.size() * kRegionsPerLeaf, 0.0f);
  const int64_t size = pool.blockSize();
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t leaf) {
    const uint32_t one = tableOfLeaf[leaf];
    if (one == kNoTable) return;
    std::vector<uint32_t> segments, candidates{one};
    for (int i = 0; i < kRegionsPerLeaf; ++i) {
      const std::array<int, 3> r{kRegionSide * (i % kRegionsPerAxis), kRegionSide * (i / kRegionsPerAxis % kRegionsPerAxis),
                                 kRegionSide * (i / (kRegionsPerAxis * kRegionsPerAxis))};
      if (one == kMixedLeaf) regionTables(pool, tableOfSegment, hierarchy, leaf, r, tables.size(), segments, candidates);
      if (candidates.empty()) continue;
      const auto [lo, hi] = pool.bytes8.empty() ? cornerRange(pool, pool.values.data() + int64_t(leaf) * size, r)
                                                : cornerRange(pool, pool.bytes8.data() + int64_t(leaf) * size, r);
      float most = 0;
      for (const uint32_t t : candidates) most = std::max(most, tables[t].maxOpacityOver(lo, hi));
      out[leaf * kRegionsPerLeaf + size_t(i)] = most > 0 ? extinctionPerVoxel(most) : 0.0f;
    }
  });
  return out;
}

}  // namespace topovol
