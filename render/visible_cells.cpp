#include "render/visible_cells.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace topovol {

namespace {

constexpr int kVoxelCells = kCornerCells * kCornerCells * kCornerCells;

// The range of each of a cell's voxel cells' eight values (numbered as uniformCornerCells numbers
// them), taken axis by axis over the block. Widened a little: interpolation in float can round
// just past the corners' values.
template <class T>
void voxelCellRanges(const BrickPool& pool, const T* block, std::array<float, kVoxelCells>& lo,
                     std::array<float, kVoxelCells>& hi) {
  const int side = pool.blockSide(), first = pool.border - 1;  // the block index of voxel cell 0
  constexpr int n = kCornerCells;
  float pairLo[n + 1][n + 1][n], pairHi[n + 1][n + 1][n];  // [z][y][x]: over x pairs
  for (int z = 0; z <= n; ++z)
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x < n; ++x) {
        const T* v = block + (first + x) + side * ((first + y) + side * (first + z));
        pairLo[z][y][x] = float(std::min(v[0], v[1]));
        pairHi[z][y][x] = float(std::max(v[0], v[1]));
      }
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const float l = std::min({pairLo[z][y][x], pairLo[z][y + 1][x], pairLo[z + 1][y][x], pairLo[z + 1][y + 1][x]});
        const float h = std::max({pairHi[z][y][x], pairHi[z][y + 1][x], pairHi[z + 1][y][x], pairHi[z + 1][y + 1][x]});
        const float slack = 1e-5f * std::max({1.0f, std::abs(l), std::abs(h)});
        const int i = x + n * (y + n * z);
        lo[i] = l - slack;
        hi[i] = h + slack;
      }
}

void voxelCellRanges(const BrickPool& pool, size_t cell, std::array<float, kVoxelCells>& lo,
                     std::array<float, kVoxelCells>& hi) {
  if (pool.bytes8.empty())
    voxelCellRanges(pool, pool.values.data() + int64_t(cell) * pool.blockSize(), lo, hi);
  else
    voxelCellRanges(pool, pool.bytes8.data() + int64_t(cell) * pool.blockSize(), lo, hi);
}

// The box of a brick's visible points (see visibleBrickBoxes), given which voxel cells of its
// cell its table can make visible.
Box3 visibleBox(const BrickPool& pool, const Brick& brick, const std::array<bool, kVoxelCells>& visible) {
  const uint32_t* labels = pool.labels.data() + size_t(brick.cell) * kCellVoxels;
  const std::array<int32_t, 3>& o = pool.cells[brick.cell].origin;
  Box3 box;
  for (int z = 0; z < kBrickSide; ++z)
    for (int y = 0; y < kBrickSide; ++y)
      for (int x = 0; x < kBrickSide; ++x) {
        if (labels[x + kBrickSide * (y + kBrickSide * z)] != brick.segment) continue;
        // The voxel's cell is cut into eight octants by the voxel cells around the voxel: octant
        // (dx, dy, dz) lies in voxel cell (x + dx, y + dy, z + dz).
        for (int k = 0; k < 8; ++k) {
          const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
          if (!visible[(x + dx) + kCornerCells * ((y + dy) + kCornerCells * (z + dz))]) continue;
          const std::array<float, 3> lo{float(o[0] + x) - 0.5f + 0.5f * dx, float(o[1] + y) - 0.5f + 0.5f * dy,
                                        float(o[2] + z) - 0.5f + 0.5f * dz};
          box.extend(lo, {lo[0] + 0.5f, lo[1] + 0.5f, lo[2] + 0.5f});
        }
      }
  return box;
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
    std::array<float, kVoxelCells> lo, hi;
    voxelCellRanges(pool, c, lo, hi);
    for (int i = 0; i < kVoxelCells; ++i)
      if (!tables[table].transparentOver(lo[i], hi[i])) out[i >> 6] |= uint64_t{1} << (i & 63);
  });
  return bits;
}

std::vector<Box3> visibleBrickBoxes(const BrickPool& pool, const std::vector<uint32_t>& brickTable,
                                    const std::vector<TransferTable>& tables) {
  // The bricks of each cell (pool.bricks is grouped by segment), so that each cell's voxel-cell
  // ranges are computed once.
  std::vector<uint32_t> firstOfCell(pool.cells.size() + 1, 0), byCell(pool.bricks.size());
  for (const Brick& b : pool.bricks) ++firstOfCell[b.cell + 1];
  for (size_t c = 0; c < pool.cells.size(); ++c) firstOfCell[c + 1] += firstOfCell[c];
  std::vector<uint32_t> next(firstOfCell.begin(), firstOfCell.end() - 1);
  for (uint32_t b = 0; b < pool.bricks.size(); ++b) byCell[next[pool.bricks[b].cell]++] = b;

  std::vector<Box3> boxes(pool.bricks.size());
  tbb::parallel_for(size_t{0}, pool.cells.size(), [&](size_t c) {
    if (firstOfCell[c] == firstOfCell[c + 1]) return;
    std::array<float, kVoxelCells> lo, hi;
    voxelCellRanges(pool, c, lo, hi);
    std::array<bool, kVoxelCells> visible;
    uint32_t visibleFor = kHiddenSegment;  // the table `visible` is for; neighbouring bricks often share one
    for (uint32_t i = firstOfCell[c]; i < firstOfCell[c + 1]; ++i) {
      const uint32_t b = byCell[i], table = brickTable[b];
      if (table == kHiddenSegment) continue;
      if (table != visibleFor) {
        for (int v = 0; v < kVoxelCells; ++v) visible[v] = !tables[table].transparentOver(lo[v], hi[v]);
        visibleFor = table;
      }
      boxes[b] = visibleBox(pool, pool.bricks[b], visible);
    }
  });
  return boxes;
}

}  // namespace topovol
