// What Embree is given (BrickBounds) under each boundary rule and classification: which boxes a ray
// must cross to collect a brick's leaf, and which part of the leaf it then samples.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/brick_bvh.h"
#include "render/transfer_table.h"

namespace topovol {

// What Embree bounds with the nearest-voxel rule: a ray need sample only where a brick's own
// samples can be visible (`visibleBoxes`, VisibleSpace::brickBoxes); in a leaf it samples the union
// of those boxes of all the leaf's bricks (hidden segments' too: hiding rebuilds nothing, and their
// samples are skipped).
BrickBounds nearestVoxelBounds(const BrickPool& pool, std::vector<Box3>&& visibleBoxes);

// Pre-integrated with the voxel rule, a step ending in a brick's voxels (its box) adds something
// only where the brick's table is not transparent over the values steps ending in its leaf run
// through (stepRanges).
BrickBounds integratedBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfBrick,
                             const std::vector<TransferTable>& tables, const std::vector<std::array<float, 2>>& ranges);

// With exact boundaries a sample can take a brick's segment up to half a voxel beyond its voxels'
// boxes (to the neighbouring voxel's centre), or a segment between its corners' in the hierarchy,
// whose reach bricks (addReachBricks) cover those cells: a ray crossing a brick whose values its
// table can show samples the whole leaf, a voxel wider. Pre-integrated, the values are those steps ending in the
// leaf run through (`ranges`, stepRanges; empty: point samples, the brick's own). With point
// samples, clipped to the visible cells of leaves of one table (`leafTables`, `cellBits`; given
// empty, not clipped). Reach bricks get covers (BrickBounds::cover): the bricks of
// their leaf's corner voxels that hold their cells.
BrickBounds exactBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfBrick,
                        const std::vector<TransferTable>& tables, const std::vector<std::array<float, 2>>& ranges,
                        const std::vector<uint32_t>& leafTables, const std::vector<uint64_t>& cellBits);

}  // namespace topovol
