// The segment rule: nearest voxel, or the exact rule's walk of the segment hierarchy.
#include "render/segment_rule.h"

#include <algorithm>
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

std::vector<uint64_t> uniformCornerCells(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment) {
  std::vector<uint64_t> bits(pool.leaves.size() * kUniformWords, 0);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const uint32_t* labels = pool.cornerLabels.data() + c * kCornerBlockSize;
    uint64_t* out = bits.data() + c * kUniformWords;
    for (int z = 0; z < kCornerCells; ++z)
      for (int y = 0; y < kCornerCells; ++y)
        for (int x = 0; x < kCornerCells; ++x) {
          const uint32_t first = tableOf(tableOfSegment, labels[x + kCornerBlockSide * (y + kCornerBlockSide * z)]);
          bool same = true;
          for (int k = 1; k < 8 && same; ++k)
            same = tableOf(tableOfSegment,
                           labels[(x + (k & 1)) + kCornerBlockSide * ((y + ((k >> 1) & 1)) +
                                                                      kCornerBlockSide * (z + (k >> 2)))]) == first;
          const int i = x + kCornerCells * (y + kCornerCells * z);
          if (same) out[i >> 6] |= uint64_t{1} << (i & 63);
        }
  });
  return bits;
}

}  // namespace topovol
