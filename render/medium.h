// The participating medium the path tracer sees: at any point, the extinction, albedo, phase
// function and emission its segment's transfer function gives its interpolated value (the segment
// chosen by the marcher's rule), and per region of 4^3 voxels a majorant that bounds the
// extinction at every point whose nearest voxel lies in the region, for delta and ratio tracking.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "render/grids/segment_volume.h"
#include "render/segment_rule.h"
#include "render/transfer_table.h"
#include "topology/topology.h"

namespace topovol {

// Opacity alpha per voxel as extinction per voxel of path, -ln(1 - alpha), the marcher's opacity
// correction read backwards; alpha = 1 is taken as 1 - 1e-6 (13.8 per voxel), so that every
// extinction is finite.
float extinctionPerVoxel(float alpha);

// The majorants' regions: each leaf's voxels in kRegionsPerAxis^3 cubes of kRegionSide voxels,
// numbered leaf * kRegionsPerLeaf + x + kRegionsPerAxis * (y + kRegionsPerAxis * z). Finer than a
// leaf, so that the hidden or transparent part of a leaf that holds a shown segment draws no
// collisions.
constexpr int kRegionSide = 4, kRegionsPerAxis = kBrickSide / kRegionSide;
constexpr int kRegionsPerLeaf = kRegionsPerAxis * kRegionsPerAxis * kRegionsPerAxis;
// Region i of a leaf: its low voxel's offset in the leaf.
inline std::array<int, 3> regionOffset(int i) {
  return {kRegionSide * (i % kRegionsPerAxis), kRegionSide * (i / kRegionsPerAxis % kRegionsPerAxis),
          kRegionSide * (i / (kRegionsPerAxis * kRegionsPerAxis))};
}
// The volume's grid of regions: regions per axis.
inline std::array<int64_t, 3> regionGrid(const BrickPool& pool) {
  return {pool.leafDims[0] * kRegionsPerAxis, pool.leafDims[1] * kRegionsPerAxis, pool.leafDims[2] * kRegionsPerAxis};
}

struct Medium {
  const BrickPool* pool = nullptr;
  const std::vector<uint32_t>* tableOfSegment = nullptr;  // segment id -> table, or kNoTable
  const std::vector<uint32_t>* tableOfLeaf = nullptr;     // as MarchScene::tableOfLeaf
  const SegmentHierarchy* hierarchy = nullptr;            // exact boundaries; null: the nearest voxel's segment
  const std::vector<uint64_t>* uniformCorners = nullptr;  // with hierarchy: uniformCornerCells
  const std::vector<TransferTable>* tables = nullptr;     // opacity per voxel (step ratio 1)
  std::vector<float> g, emission;                         // per table (TransferFunction::g, emission)
  double perWorldUnit = 1;    // extinction per world unit over extinctionPerVoxel: density scale / voxel length
  std::vector<float> majorant;  // per region, per world unit (mediumBounds)
  // Per leaf, kUniformWords words of bits over its voxel cells (mediumBounds): a point in a clear
  // cell has no extinction, its value unread. Empty: every cell may be visible.
  std::vector<uint64_t> visibleCells;
  // Per region, the box of its points in visible cells (mediumBounds): tracking runs only there.
  std::vector<uint32_t> regionBox;
  // Over the volume's grid of regions (regionGrid, x fastest), regionDistances: 0 where a region
  // has a majorant > 0.
  std::vector<uint8_t> regionDistance;
  // Index space: the box around the regions' boxes (regionBox), within the volume's box (outside
  // it nothing is visible); empty (lo > hi) if there is none.
  Vec3 visibleLo{0, 0, 0}, visibleHi{-1, -1, -1};
};

// A region's box, packed: per axis a (3 bits) and b (3 bits above them), the first and the last
// of the voxel cells 0..kRegionSide its points can lie in (cell k between its low voxel + k - 1
// and + k) that is visible; kNoRegionBox where none is (its majorant is then 0).
constexpr uint32_t kNoRegionBox = UINT32_MAX;
// Per region of the volume's grid of regions (x fastest), how many regions away along some axis
// the nearest with a majorant > 0 is (its Chebyshev distance; 0: it has one itself), at most
// kMostRegionDistance: a walk in a region at distance k >= 2 skips the empty cube of the regions
// within k - 1 of it.
constexpr int kMostRegionDistance = 8;
std::vector<uint8_t> regionDistances(const BrickPool& pool, const std::vector<float>& majorant);

// The box in index space of a region whose low voxel is `first`: the cells' boxes, within the
// points whose nearest voxel lies in the region.
inline void regionBoxBounds(uint32_t box, const std::array<int64_t, 3>& first, Vec3& lo, Vec3& hi) {
  for (int a = 0; a < 3; ++a) {
    const int cellLo = int(box >> (6 * a) & 7), cellHi = int(box >> (6 * a + 3) & 7);
    lo[a] = double(first[a]) + std::max(-0.5, double(cellLo - 1));
    hi[a] = double(first[a]) + std::min(kRegionSide - 0.5, double(cellHi));
  }
}

// What the medium holds at a point; sigma 0 (and table kNoTable) where nothing shown is.
struct MediumPoint {
  float sigma = 0;                       // extinction per world unit
  std::array<float, 3> albedo{0, 0, 0};  // the colour (linear)
  uint32_t table = kNoTable;
};

// At index-space point p.
MediumPoint mediumAt(const Medium& medium, const Vec3& p);

// What tracking needs to know of each leaf, in one pass over its voxel cells. A point of a voxel
// cell has its value in the range of the cell's eight, and takes a table the scene's rule allows
// there: the leaf's one table; with the nearest-voxel rule a corner's; with exact boundaries
// (`hierarchy`, `uniformCorners` from uniformCornerCells) the cell's one table where it is
// uniform, the child's above (or below) the node where the corners hold a segment and its parent
// and the parent's on the other side, else a table of the segments on the tree paths between its
// corners'. `visibleCells` (as Medium's): set where one of those tables is not transparent over
// the values it can have there. Per region, `majorant`: the most extinction per voxel
// (extinctionPerVoxel) of its points, the greatest opacity of each such table over the values it
// can have in the region's visible cells; `box`: the box of those cells (0 and kNoRegionBox where
// there are none).
struct MediumBounds {
  std::vector<uint64_t> visibleCells;
  std::vector<float> majorant;
  std::vector<uint32_t> box;
};
MediumBounds mediumBounds(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment,
                          const std::vector<uint32_t>& tableOfLeaf, const std::vector<TransferTable>& tables,
                          const SegmentHierarchy* hierarchy, const std::vector<uint64_t>* uniformCorners);

}  // namespace topovol
