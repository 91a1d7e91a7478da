// The segment rule: nearest voxel, or the exact rule's walk of the segment hierarchy.
#include "render/segment_rule.h"

#include <algorithm>
#include <array>
#include <vector>

#include <tbb/parallel_for.h>

namespace topovol {

void addCornerLabels(BrickPool& pool, const LargeVector<uint32_t>& voxelSegment) {
  pool.cornerLabels.resize(pool.leaves.size() * kCornerBlockSize);
  const auto& d = pool.dims;
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const std::array<int32_t, 3>& o = pool.leaves[c].origin;
    uint32_t* out = pool.cornerLabels.data() + c * kCornerBlockSize;
    for (int z = 0; z < kCornerBlockSide; ++z)
      for (int y = 0; y < kCornerBlockSide; ++y)
        for (int x = 0; x < kCornerBlockSide; ++x) {
          const int64_t vx = std::clamp<int64_t>(o[0] + x - 1, 0, d[0] - 1);
          const int64_t vy = std::clamp<int64_t>(o[1] + y - 1, 0, d[1] - 1);
          const int64_t vz = std::clamp<int64_t>(o[2] + z - 1, 0, d[2] - 1);
          *out++ = voxelSegment[size_t(vx + d[0] * (vy + d[1] * vz))];
        }
  });
}

namespace {

// The one table every sample takes in a voxel cell whose corners hold `segments` (distinct, some
// perhaps kNoSegment; used up), or kMixedLeaf.
uint32_t oneTable(const SegmentHierarchy& h, const std::vector<uint32_t>& tableOfSegment,
                  std::vector<uint32_t>& segments) {
  const uint32_t first = tableOf(tableOfSegment, segments[0]);
  if (std::any_of(segments.begin(), segments.end(), [&](uint32_t s) { return tableOf(tableOfSegment, s) != first; }))
    return kMixedLeaf;
  segments.erase(std::remove(segments.begin(), segments.end(), kNoSegment), segments.end());
  bool same = true;
  const bool walked = forSpanningSegments(h, segments, [&](uint32_t s) { same &= tableOfSegment[s] == first; });
  return walked && same ? first : kMixedLeaf;
}

}  // namespace

UniformCells uniformCornerCells(const BrickPool& pool, const SegmentHierarchy& h,
                                const std::vector<uint32_t>& tableOfSegment) {
  UniformCells out;
  out.bits.assign(pool.leaves.size() * kUniformWords, 0);
  out.tableOfLeaf.assign(pool.leaves.size(), kMixedLeaf);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const uint32_t* labels = pool.cornerLabels.data() + c * kCornerBlockSize;
    uint64_t* bits = out.bits.data() + c * kUniformWords;
    std::vector<uint32_t> segments;
    uint32_t leafTable = kMixedLeaf;  // the first cell's table, kMixedLeaf once two differ
    for (int z = 0; z < kCornerCells; ++z)
      for (int y = 0; y < kCornerCells; ++y)
        for (int x = 0; x < kCornerCells; ++x) {
          std::array<uint32_t, 8> corner;
          for (int k = 0; k < 8; ++k)
            corner[k] = labels[(x + (k & 1)) + kCornerBlockSide * ((y + ((k >> 1) & 1)) + kCornerBlockSide * (z + (k >> 2)))];
          uint32_t table = tableOf(tableOfSegment, corner[0]);
          if (std::any_of(corner.begin() + 1, corner.end(), [&](uint32_t s) { return s != corner[0]; })) {
            segments.clear();  // (most cells hold one segment)
            for (const uint32_t s : corner)
              if (std::find(segments.begin(), segments.end(), s) == segments.end()) segments.push_back(s);
            table = oneTable(h, tableOfSegment, segments);
          }
          const int i = x + kCornerCells * (y + kCornerCells * z);
          if (table != kMixedLeaf) bits[i >> 6] |= uint64_t{1} << (i & 63);
          if (i == 0) leafTable = table;
          if (table != leafTable) leafTable = kMixedLeaf;
        }
    out.tableOfLeaf[c] = leafTable;
  });
  return out;
}

}  // namespace topovol
