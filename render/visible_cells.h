// Empty space inside the bricks: per leaf, which of the voxel cells its samples can lie in could
// give a visible sample (the marcher skips the others without interpolating them), and per brick
// the box of its points that could (Embree's bounds, so rays skip the rest of the brick).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/grids/segment_volume.h"
#include "render/segment_rule.h"
#include "render/transfer_table.h"

namespace topovol {

constexpr int kVoxelCells = kCornerCells * kCornerCells * kCornerCells;  // a leaf's, as its bits number them

// The range of each of a leaf's voxel cells' eight values, widened a little (interpolation in
// float can round just past them); with `widened`, of the values of the 3^3 voxel cells around
// each instead (the block's border must be 2).
void voxelCellRanges(const BrickPool& pool, size_t leaf, bool widened, std::array<float, kVoxelCells>& lo,
                     std::array<float, kVoxelCells>& hi);

// Where samples can be visible, as the marcher and Embree need it.
struct VisibleSpace {
  // Per leaf, kUniformWords words of bits over the kCornerCells^3 voxel cells a sample in it can
  // lie in (numbered as uniformCornerCells numbers them): set unless the leaf's one table
  // (tableOfLeaf) is transparent over the range of that voxel cell's eight values. A sample's value
  // lies in that range, so where the bit is clear its opacity is 0. Cells without one table
  // (mixed) have every bit set. Widened (for pre-integrated steps of at most a voxel), a bit is
  // clear only where the table is transparent over the values of the 3^3 voxel cells around it.
  std::vector<uint64_t> voxelCellBits;
  // Per brick of the pool, the box of the points where a sample can take the brick's segment by
  // the nearest-voxel rule and be visible: the parts of its voxels' own boxes (within half a voxel
  // of each) that lie in a voxel cell over whose eight values the brick's table (tableOfBrick: per
  // brick, kNoTable for none) is not transparent. Empty where there are none. Tighter than
  // the brick's box wherever the transfer function hides part of it, so rays skip that part too.
  std::vector<Box3> brickBoxes;
};

// Either part or both in one pass over the leaves (they share most of the work); a part whose
// tables are given empty is left empty. `widenedBits` needs the pool's border at 2.
VisibleSpace visibleSpace(const BrickPool& pool, const std::vector<uint32_t>& tableOfLeaf,
                          const std::vector<uint32_t>& tableOfBrick, const std::vector<TransferTable>& tables,
                          bool widenedBits = false);

// Exact boundaries with point samples: where every sample in a leaf takes one table (`tableOfLeaf`
// not kMixedLeaf), only the leaf's voxel cells whose bit is set in `voxelCellBits` (as
// VisibleSpace has them) can hold a visible sample, so each of the leaf's bricks' `hit` boxes
// shrinks to the part of them those cells fill, and the leaf's `leafSpan` to their box, as the
// voxel rule's visible boxes do. Boxes of mixed leaves stay as they are.
void clipToVisibleCells(const BrickPool& pool, const std::vector<uint32_t>& tableOfLeaf,
                        const std::vector<uint64_t>& voxelCellBits, std::vector<Box3>& hit,
                        std::vector<Box3>& leafSpan);

// With exact boundaries, the bits of mixed leaves (which visibleSpace sets all) cleared where a
// voxel cell takes one table (`uniformCorners`: uniformCornerCells's bits for `tableOfSegment`)
// and that table is none or transparent over the cell's eight values. Cells that can take several
// tables stay set.
void clearMixedLeafCells(const BrickPool& pool, const std::vector<uint32_t>& tableOfLeaf,
                         const std::vector<uint64_t>& uniformCorners, const std::vector<uint32_t>& tableOfSegment,
                         const std::vector<TransferTable>& tables, std::vector<uint64_t>& voxelCellBits);

// Per leaf, the range of the values a pre-integrated step of `stepVoxels` (along any axis at most)
// ending at a sample in it runs through: both its samples read blocks of leaves within reach, so
// their values and all between lie in those blocks' range. Where the step's table is transparent
// over it the step adds nothing. Past a few leaves' reach, the range of all the leaves.
std::vector<std::array<float, 2>> stepRanges(const BrickPool& pool, double stepVoxels);

// The leaves a step of `stepVoxels` can reach beyond its end's leaf, as stepRanges counts them.
int stepReach(double stepVoxels);

// Whether a sample at block coordinates (qx, qy, qz) of a leaf with bits `voxelCellBits` may be
// visible; true outside the leaf's voxel cells too (a sample just past the volume's box, which
// the exact rule's extra sample can be, clamped to the last leaf).
inline bool mayBeVisible(const uint64_t* voxelCellBits, int border, float qx, float qy, float qz) {
  const unsigned x = unsigned(int(qx) - border + 1), y = unsigned(int(qy) - border + 1),
                 z = unsigned(int(qz) - border + 1);
  if (qx < 0 || qy < 0 || qz < 0 || x >= unsigned(kCornerCells) || y >= unsigned(kCornerCells) ||
      z >= unsigned(kCornerCells))
    return true;
  const unsigned i = x + kCornerCells * (y + kCornerCells * z);
  return voxelCellBits[i >> 6] >> (i & 63) & 1;
}

}  // namespace topovol
