#include "render/visible_cells.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace topovol {

namespace {

// The bits of one cell: the voxel cells' value ranges, taken axis by axis over the block.
template <class T>
void cellBits(const BrickPool& pool, const T* block, const TransferTable& table, uint64_t* out) {
  const int side = pool.blockSide(), first = pool.border - 1;  // the block index of voxel cell 0
  constexpr int n = kCornerCells;
  float lo[n + 1][n + 1][n], hi[n + 1][n + 1][n];  // [z][y][x]: over x pairs
  for (int z = 0; z <= n; ++z)
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x < n; ++x) {
        const T* v = block + (first + x) + side * ((first + y) + side * (first + z));
        lo[z][y][x] = float(std::min(v[0], v[1]));
        hi[z][y][x] = float(std::max(v[0], v[1]));
      }
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const float l = std::min({lo[z][y][x], lo[z][y + 1][x], lo[z + 1][y][x], lo[z + 1][y + 1][x]});
        const float h = std::max({hi[z][y][x], hi[z][y + 1][x], hi[z + 1][y][x], hi[z + 1][y + 1][x]});
        const int i = x + n * (y + n * z);
        // Widened a little: interpolation in float can round just past the corners' values.
        const float slack = 1e-5f * std::max({1.0f, std::abs(l), std::abs(h)});
        if (!table.transparentOver(l - slack, h + slack)) out[i >> 6] |= uint64_t{1} << (i & 63);
      }
}

}  // namespace

std::vector<uint64_t> visibleVoxelCells(const BrickPool& pool, const std::vector<uint32_t>& cellTable,
                                        const std::vector<TransferTable>& tables) {
  std::vector<uint64_t> bits(pool.cells.size() * kUniformWords, 0);
  tbb::parallel_for(size_t{0}, pool.cells.size(), [&](size_t c) {
    uint64_t* out = bits.data() + c * kUniformWords;
    const uint32_t table = cellTable[c];
    if (table == kMixedCell) {
      std::fill(out, out + kUniformWords, ~uint64_t{0});
      return;
    }
    if (table == kHiddenSegment) return;  // never sampled for itself
    if (pool.bytes8.empty())
      cellBits(pool, pool.values.data() + int64_t(c) * pool.blockSize(), tables[table], out);
    else
      cellBits(pool, pool.bytes8.data() + int64_t(c) * pool.blockSize(), tables[table], out);
  });
  return bits;
}

}  // namespace topovol
