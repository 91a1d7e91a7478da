// Visible space: per leaf the voxel cells a table can show, and each brick's visible box.
#include "render/visible_cells.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

namespace topovol {

namespace {

// The range of the eight values of each of n^3 voxel cells, the first at block index `first` on
// each axis, taken axis by axis over the block (numbered x fastest). Widened a little:
// interpolation in float can round just past the corners' values.
template <int n, class T> void cellRanges(const BrickPool& pool, const T* block, int first, float* lo, float* hi) {
  const int side = pool.blockSide();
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

// The range of each of a leaf's voxel cells' eight values (numbered as uniformCornerCells numbers
// them); with `widened`, of the values of the 3^3 voxel cells around each instead (the block's
// border must be 2): where a step of at most a voxel ends in a cell, both its samples lie there.
template <class T> void voxelCellRanges(const BrickPool& pool, const T* block, bool widened,
                                        std::array<float, kVoxelCells>& lo, std::array<float, kVoxelCells>& hi) {
  if (!widened) return cellRanges<kCornerCells>(pool, block, pool.border - 1, lo.data(), hi.data());
  constexpr int n = kCornerCells + 2;  // from one cell before voxel cell 0 to one after the last
  std::array<float, n * n * n> wideLo, wideHi;
  cellRanges<n>(pool, block, pool.border - 2, wideLo.data(), wideHi.data());
  for (int z = 0, i = 0; z < kCornerCells; ++z)
    for (int y = 0; y < kCornerCells; ++y)
      for (int x = 0; x < kCornerCells; ++x, ++i) {
        float l = INFINITY, h = -INFINITY;
        for (int dz = 0; dz < 3; ++dz)
          for (int dy = 0; dy < 3; ++dy)
            for (int dx = 0; dx < 3; ++dx) {
              const int j = (x + dx) + n * ((y + dy) + n * (z + dz));
              l = std::min(l, wideLo[j]), h = std::max(h, wideHi[j]);
            }
        lo[i] = l, hi[i] = h;
      }
}

// Which voxel cells of a leaf a table can make visible, as rows along x: bit x of [z][y].
using VoxelCellRows = std::array<std::array<uint16_t, kCornerCells>, kCornerCells>;

VoxelCellRows visibleRows(const std::array<float, kVoxelCells>& lo, const std::array<float, kVoxelCells>& hi,
                          const TransferTable& table) {
  std::array<bool, kVoxelCells> transparent;
  table.transparentOver(lo.data(), hi.data(), kVoxelCells, transparent.data());
  VoxelCellRows rows{};
  for (int z = 0, i = 0; z < kCornerCells; ++z)
    for (int y = 0; y < kCornerCells; ++y)
      for (int x = 0; x < kCornerCells; ++x, ++i) rows[z][y] |= uint16_t(unsigned(!transparent[i]) << x);
  return rows;
}

// The box of a brick's visible points (see visibleBrickBoxes), a row of voxels at a time.
Box3 visibleBox(const BrickPool& pool, const Brick& brick, const VoxelCellRows& visible) {
  const uint32_t* labels = pool.labels.data() + size_t(brick.leaf) * kLeafVoxels;
  const std::array<int32_t, 3>& o = pool.leaves[brick.leaf].origin;
  Box3 box;
  for (int z = 0; z < kBrickSide; ++z)
    for (int y = 0; y < kBrickSide; ++y) {
      unsigned voxels = 0;  // bit x: voxel (x, y, z) is the brick's
      for (int x = 0; x < kBrickSide; ++x)
        voxels |= unsigned(labels[x + kBrickSide * (y + kBrickSide * z)] == brick.segment) << x;
      if (!voxels) continue;
      // A voxel's box is cut into eight octants by the voxel cells around the voxel: octant
      // (dx, dy, dz) of voxel x lies in voxel cell (x + dx, y + dy, z + dz).
      for (int k = 0; k < 8; ++k) {
        const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
        const unsigned row = voxels & (unsigned(visible[z + dz][y + dy]) >> dx);
        if (!row) continue;
        const int first = __builtin_ctz(row), last = 31 - __builtin_clz(row);
        const float x0 = float(o[0] + first) - 0.5f + 0.5f * dx, x1 = float(o[0] + last) - 0.5f + 0.5f * dx + 0.5f;
        const float y0 = float(o[1] + y) - 0.5f + 0.5f * dy, z0 = float(o[2] + z) - 0.5f + 0.5f * dz;
        box.extend({x0, y0, z0}, {x1, y0 + 0.5f, z0 + 0.5f});
      }
    }
  return box;
}

// The range of a leaf's whole block, borders included.
template <class T> std::array<float, 2> blockRange(const T* block, int64_t size) {
  const auto [lo, hi] = std::minmax_element(block, block + size);
  return {float(*lo), float(*hi)};
}

// Each cell of a leafDims grid of ranges widened to the union over the cells within `reach` along
// `axis`.
void dilate(std::vector<std::array<float, 2>>& grid, const std::array<int64_t, 3>& dims, int axis, int reach) {
  const int64_t stride = axis == 0 ? 1 : axis == 1 ? dims[0] : dims[0] * dims[1], n = dims[axis];
  const int64_t lines = int64_t(grid.size()) / n;
  std::vector<std::array<float, 2>> in = grid;
  tbb::parallel_for(int64_t{0}, lines, [&](int64_t line) {
    // The line's first cell: `line` counts the cells with index 0 along `axis`.
    const int64_t first = (line / stride) * stride * n + line % stride;
    for (int64_t i = 0; i < n; ++i) {
      std::array<float, 2> r{INFINITY, -INFINITY};
      for (int64_t j = std::max<int64_t>(0, i - reach); j <= std::min(n - 1, i + reach); ++j) {
        r[0] = std::min(r[0], in[first + j * stride][0]);
        r[1] = std::max(r[1], in[first + j * stride][1]);
      }
      grid[first + i * stride] = r;
    }
  });
}

}  // namespace

void voxelCellRanges(const BrickPool& pool, size_t leaf, bool widened, std::array<float, kVoxelCells>& lo,
                     std::array<float, kVoxelCells>& hi) {
  if (pool.bytes8.empty())
    voxelCellRanges(pool, pool.values.data() + int64_t(leaf) * pool.blockSize(), widened, lo, hi);
  else
    voxelCellRanges(pool, pool.bytes8.data() + int64_t(leaf) * pool.blockSize(), widened, lo, hi);
}

int stepReach(double stepVoxels) {
  // Two samples a step apart have nearest voxels ceil(step) + 1 apart at most on each axis.
  constexpr double kFar = 1e6;
  return int((std::ceil(std::min(stepVoxels, kFar)) + 1) / kBrickSide) + 1;
}

std::vector<std::array<float, 2>> stepRanges(const BrickPool& pool, double stepVoxels) {
  std::vector<std::array<float, 2>> own(pool.leaves.size());
  tbb::parallel_for(size_t{0}, own.size(), [&](size_t c) {
    own[c] = pool.bytes8.empty() ? blockRange(pool.values.data() + int64_t(c) * pool.blockSize(), pool.blockSize())
                                 : blockRange(pool.bytes8.data() + int64_t(c) * pool.blockSize(), pool.blockSize());
  });
  constexpr int kMostReach = 4;  // beyond it, one range for all (a step of 30 voxels or more)
  const int reach = stepReach(stepVoxels);
  if (reach > kMostReach) {
    std::array<float, 2> all{INFINITY, -INFINITY};
    for (const auto& r : own) all = {std::min(all[0], r[0]), std::max(all[1], r[1])};
    return std::vector<std::array<float, 2>>(own.size(), all);
  }
  std::vector<std::array<float, 2>> grid(pool.leafIndex.size(), {INFINITY, -INFINITY});
  for (size_t i = 0; i < grid.size(); ++i)
    if (pool.leafIndex[i] >= 0) grid[i] = own[pool.leafIndex[i]];
  for (int axis = 0; axis < 3; ++axis) dilate(grid, pool.leafDims, axis, reach);
  for (size_t i = 0; i < grid.size(); ++i)
    if (pool.leafIndex[i] >= 0) own[pool.leafIndex[i]] = grid[i];
  return own;
}

VisibleSpace visibleSpace(const BrickPool& pool, const std::vector<uint32_t>& tableOfLeaf,
                          const std::vector<uint32_t>& tableOfBrick, const std::vector<TransferTable>& tables,
                          bool widenedBits) {
  VisibleSpace out;
  const bool withBits = !tableOfLeaf.empty(), boxes = !tableOfBrick.empty();
  if (withBits) out.voxelCellBits.assign(pool.leaves.size() * kUniformWords, 0);
  if (boxes) out.brickBoxes.resize(pool.bricks.size());
  // The bricks of each leaf (pool.bricks is grouped by segment).
  std::vector<uint32_t> firstOfLeaf(pool.leaves.size() + 1, 0), byLeaf(boxes ? pool.bricks.size() : 0);
  if (boxes) {
    for (const Brick& b : pool.bricks) ++firstOfLeaf[b.leaf + 1];
    for (size_t c = 0; c < pool.leaves.size(); ++c) firstOfLeaf[c + 1] += firstOfLeaf[c];
    std::vector<uint32_t> next(firstOfLeaf.begin(), firstOfLeaf.end() - 1);
    for (uint32_t b = 0; b < pool.bricks.size(); ++b) byLeaf[next[pool.bricks[b].leaf]++] = b;
  }
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const uint32_t table = withBits ? tableOfLeaf[c] : kNoTable;  // the leaf's own (kNoTable: no bits to set)
    if (table == kMixedLeaf) std::fill_n(out.voxelCellBits.data() + c * kUniformWords, kUniformWords, ~uint64_t{0});
    const bool leafNeedsRows = table < kMixedLeaf;
    if (!leafNeedsRows && firstOfLeaf[c] == firstOfLeaf[c + 1]) return;
    std::array<float, kVoxelCells> lo, hi, wideLo, wideHi;
    voxelCellRanges(pool, c, false, lo, hi);
    if (widenedBits && leafNeedsRows) voxelCellRanges(pool, c, true, wideLo, wideHi);
    VoxelCellRows visible;
    uint32_t visibleFor = kNoTable;  // the table `visible` is for: a leaf's bricks mostly share its one
    auto rowsFor = [&](uint32_t t) -> const VoxelCellRows& {
      if (t != visibleFor) visible = visibleRows(lo, hi, tables[t]), visibleFor = t;
      return visible;
    };
    if (leafNeedsRows) {  // the rows laid end to end
      const VoxelCellRows rows = widenedBits ? visibleRows(wideLo, wideHi, tables[table]) : rowsFor(table);
      uint64_t* bits = out.voxelCellBits.data() + c * kUniformWords;
      for (int z = 0, i = 0; z < kCornerCells; ++z)
        for (int y = 0; y < kCornerCells; ++y)
          for (int x = 0; x < kCornerCells; ++x, ++i) bits[i >> 6] |= uint64_t(rows[z][y] >> x & 1) << (i & 63);
    }
    for (uint32_t i = firstOfLeaf[c]; i < firstOfLeaf[c + 1]; ++i) {
      const uint32_t b = byLeaf[i];
      if (tableOfBrick[b] != kNoTable) out.brickBoxes[b] = visibleBox(pool, pool.bricks[b], rowsFor(tableOfBrick[b]));
    }
  });
  return out;
}

void clearMixedLeafCells(const BrickPool& pool, const std::vector<uint32_t>& tableOfLeaf,
                         const std::vector<uint64_t>& uniformCorners, const std::vector<uint32_t>& tableOfSegment,
                         const std::vector<TransferTable>& tables, std::vector<uint64_t>& voxelCellBits) {
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    if (tableOfLeaf[c] != kMixedLeaf) return;
    std::array<float, kVoxelCells> lo, hi;
    voxelCellRanges(pool, c, false, lo, hi);
    const uint64_t* uniform = uniformCorners.data() + c * kUniformWords;
    uint64_t* bits = voxelCellBits.data() + c * kUniformWords;
    for (int z = 0, i = 0; z < kCornerCells; ++z)
      for (int y = 0; y < kCornerCells; ++y)
        for (int x = 0; x < kCornerCells; ++x, ++i) {
          if (!(uniform[i >> 6] >> (i & 63) & 1)) continue;  // (several tables)
          const uint32_t t = tableOf(tableOfSegment, firstCornerSegment(pool, uint32_t(c), {x, y, z}));
          if (t == kNoTable || tables[t].transparentOver(lo[size_t(i)], hi[size_t(i)]))
            bits[i >> 6] &= ~(uint64_t{1} << (i & 63));
        }
  });
}

void clipToVisibleCells(const BrickPool& pool, const std::vector<uint32_t>& tableOfLeaf,
                        const std::vector<uint64_t>& voxelCellBits, std::vector<Box3>& hit,
                        std::vector<Box3>& leafSpan) {
  std::vector<std::vector<uint32_t>> bricksOfLeaf(pool.leaves.size());
  for (uint32_t b = 0; b < pool.bricks.size(); ++b) bricksOfLeaf[pool.bricks[b].leaf].push_back(b);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    if (tableOfLeaf[c] == kMixedLeaf) return;
    const uint64_t* bits = voxelCellBits.data() + c * kUniformWords;
    const std::array<int32_t, 3>& o = pool.leaves[c].origin;
    std::vector<Box3> shrunk(bricksOfLeaf[c].size());
    Box3 cells;
    for (int z = 0, i = 0; z < kCornerCells; ++z)
      for (int y = 0; y < kCornerCells; ++y)
        for (int x = 0; x < kCornerCells; ++x, ++i) {
          if (!(bits[i >> 6] >> (i & 63) & 1)) continue;
          const Box3 cell = cornerCellBox(o, x, y, z);
          cells.extend(cell.lo, cell.hi);
          for (size_t k = 0; k < shrunk.size(); ++k) {
            const Box3 part = cell.intersected(hit[bricksOfLeaf[c][k]]);  // (a shared face counts)
            if (!part.empty()) shrunk[k].extend(part.lo, part.hi);
          }
        }
    for (size_t k = 0; k < shrunk.size(); ++k) hit[bricksOfLeaf[c][k]] = shrunk[k];
    leafSpan[c] = leafSpan[c].intersected(cells);
  });
}

}  // namespace topovol
