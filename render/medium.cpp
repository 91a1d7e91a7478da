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

// The range of the values at the corners of the voxel cells a point of the leaf can lie in: the
// kCornerCells + 1 voxels from one before the leaf on each axis, whatever the block's border.
template <class T> std::array<float, 2> cornerRange(const BrickPool& pool, const T* block) {
  const int side = pool.blockSide(), first = pool.border - 1;
  float lo = INFINITY, hi = -INFINITY;
  for (int z = first; z <= first + kCornerCells; ++z)
    for (int y = first; y <= first + kCornerCells; ++y)
      for (int x = first; x <= first + kCornerCells; ++x) {
        const float v = float(block[x + side * (y + side * z)]);
        lo = std::min(lo, v), hi = std::max(hi, v);
      }
  return {lo, hi};
}

}  // namespace

MediumPoint mediumAt(const Medium& m, const Vec3& p) {
  const BrickPool& pool = *m.pool;
  return pool.bytes8.empty() ? mediumAt(m, p, pool.values.data()) : mediumAt(m, p, pool.bytes8.data());
}

std::vector<float> leafMajorants(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment,
                                 const std::vector<uint32_t>& tableOfLeaf, const std::vector<TransferTable>& tables,
                                 bool exact) {
  std::vector<float> out(pool.leaves.size(), 0.0f);
  const int64_t size = pool.blockSize();
  tbb::parallel_for(size_t{0}, out.size(), [&](size_t leaf) {
    const uint32_t one = tableOfLeaf[leaf];
    if (one == kNoTable) return;
    const auto [lo, hi] = pool.bytes8.empty() ? cornerRange(pool, pool.values.data() + int64_t(leaf) * size)
                                              : cornerRange(pool, pool.bytes8.data() + int64_t(leaf) * size);
    std::vector<char> candidate(tables.size(), 0);
    if (one != kMixedLeaf) {
      candidate[one] = 1;
    } else if (exact) {
      std::fill(candidate.begin(), candidate.end(), 1);
    } else {
      for (int v = 0; v < kLeafVoxels; ++v) {
        const uint32_t t = tableOf(tableOfSegment, pool.labels[leaf * kLeafVoxels + size_t(v)]);
        if (t != kNoTable) candidate[t] = 1;
      }
    }
    float most = 0;
    for (size_t t = 0; t < tables.size(); ++t)
      if (candidate[t]) most = std::max(most, tables[t].maxOpacityOver(lo, hi));
    out[leaf] = most > 0 ? extinctionPerVoxel(most) : 0.0f;
  });
  return out;
}

}  // namespace topovol
