// What Embree bounds (BrickBounds) under each boundary rule and classification.
#include "render/brick_bounds.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "render/segment_rule.h"
#include "render/visible_cells.h"

namespace topovol {

namespace {

// A reach brick's covers: for each voxel cell it can be sampled in (within its box and its hit
// box; of uniform leaves, the visible ones), the brick of its leaf of a corner voxel of the cell
// there whose hit box holds that part of the cell. Every cell has a corner in the leaf, whose
// brick's box, widened by kExactReach, holds the cell; a cell where none does (the corners'
// tables transparent there) leaves the reach brick without covers.
void addCovers(const BrickPool& pool, const std::vector<uint32_t>& leafTables, const std::vector<uint64_t>& cellBits,
               BrickBounds& bounds) {
  std::vector<std::vector<uint32_t>> found(pool.bricks.size());
  std::vector<std::vector<uint32_t>> bricksOfLeaf(pool.leaves.size());  // other than reach bricks, with hit boxes
  for (uint32_t b = 0; b < pool.bricks.size(); ++b)
    if (!pool.bricks[b].reach && !bounds.hit[b].empty()) bricksOfLeaf[pool.bricks[b].leaf].push_back(b);
  tbb::parallel_for(size_t{0}, pool.bricks.size(), [&](size_t r) {
    const Brick& reach = pool.bricks[r];
    const Box3 needed = reach.box.intersected(bounds.hit[r]);
    if (!reach.reach || needed.empty()) return;
    const std::array<int32_t, 3>& o = pool.leaves[reach.leaf].origin;
    const bool skipHidden = !leafTables.empty() && leafTables[reach.leaf] != kMixedLeaf;
    std::vector<uint32_t> covers;
    std::array<int, 3> from, to;
    for (int a = 0; a < 3; ++a) {
      from[a] = std::max(0, int(std::floor(needed.lo[a])) - o[a] + 1);
      to[a] = std::min(kCornerCells, int(std::ceil(needed.hi[a])) - o[a] + 1);
    }
    for (int z = from[2]; z < to[2]; ++z)
      for (int y = from[1]; y < to[1]; ++y)
        for (int x = from[0]; x < to[0]; ++x) {
          const int i = x + kCornerCells * (y + kCornerCells * z);
          if (skipHidden && !(cellBits[size_t(reach.leaf) * kUniformWords + size_t(i >> 6)] >> (i & 63) & 1)) continue;
          const Box3 cell = cornerCellBox(o, x, y, z).intersected(needed);
          if (!(cell.lo[0] < cell.hi[0] && cell.lo[1] < cell.hi[1] && cell.lo[2] < cell.hi[2])) continue;
          const auto holds = [&](uint32_t b) { return bounds.hit[b].holds(cell); };
          if (std::any_of(covers.begin(), covers.end(), holds)) continue;
          uint32_t cover = kNoSegment;
          for (int k = 0; k < 8 && cover == kNoSegment; ++k) {
            const int lx = x - 1 + (k & 1), ly = y - 1 + (k >> 1 & 1), lz = z - 1 + (k >> 2);
            if (std::min({lx, ly, lz}) < 0 || std::max({lx, ly, lz}) >= kBrickSide) continue;
            const uint32_t segment = pool.label(reach.leaf, lx, ly, lz);
            for (const uint32_t b : bricksOfLeaf[reach.leaf])
              if (pool.bricks[b].segment == segment && holds(b)) cover = b;
          }
          if (cover == kNoSegment) return;  // (found[r] stays empty)
          covers.push_back(cover);
        }
    found[r] = std::move(covers);
  });
  bounds.coverStart.assign(1, 0);
  for (const std::vector<uint32_t>& covers : found) {
    bounds.cover.insert(bounds.cover.end(), covers.begin(), covers.end());
    bounds.coverStart.push_back(uint32_t(bounds.cover.size()));
  }
}

}  // namespace

BrickBounds nearestVoxelBounds(const BrickPool& pool, std::vector<Box3>&& visibleBoxes) {
  BrickBounds out;
  out.leafSpan.resize(pool.leaves.size());
  out.hit = std::move(visibleBoxes);
  for (size_t b = 0; b < out.hit.size(); ++b)
    if (!out.hit[b].empty()) out.leafSpan[pool.bricks[b].leaf].extend(out.hit[b].lo, out.hit[b].hi);
  return out;
}

BrickBounds integratedBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfBrick,
                             const std::vector<TransferTable>& tables,
                             const std::vector<std::array<float, 2>>& ranges) {
  std::vector<Box3> boxes(pool.bricks.size());
  for (size_t b = 0; b < boxes.size(); ++b) {
    const Brick& brick = pool.bricks[b];
    if (!tables[tableOfBrick[b]].transparentOver(ranges[brick.leaf][0], ranges[brick.leaf][1])) boxes[b] = brick.box;
  }
  return nearestVoxelBounds(pool, std::move(boxes));
}

BrickBounds exactBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfBrick,
                        const std::vector<TransferTable>& tables, const std::vector<std::array<float, 2>>& ranges,
                        const std::vector<uint32_t>& leafTables, const std::vector<uint64_t>& cellBits) {
  BrickBounds out;
  out.hit.resize(pool.bricks.size());
  for (size_t b = 0; b < out.hit.size(); ++b) {
    const Brick& brick = pool.bricks[b];
    const auto [lo, hi] = ranges.empty() ? std::array<float, 2>{brick.lo, brick.hi} : ranges[brick.leaf];
    if (!tables[tableOfBrick[b]].transparentOver(lo, hi)) out.hit[b] = brick.box.widened(kExactReach);
  }
  out.leafSpan.resize(pool.leaves.size());
  for (size_t c = 0; c < pool.leaves.size(); ++c) {
    const std::array<int32_t, 3>& o = pool.leaves[c].origin;
    out.leafSpan[c].extend({o[0] - 0.5f, o[1] - 0.5f, o[2] - 0.5f},
                           {o[0] + kBrickSide - 0.5f, o[1] + kBrickSide - 0.5f, o[2] + kBrickSide - 0.5f});
    out.leafSpan[c] = out.leafSpan[c].widened(2 * kExactReach);
  }
  if (!leafTables.empty()) clipToVisibleCells(pool, leafTables, cellBits, out.hit, out.leafSpan);
  addCovers(pool, leafTables, cellBits, out);
  return out;
}

}  // namespace topovol
