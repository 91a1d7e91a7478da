// Which segment a ray sample belongs to: the one place that decides it, by the nearest voxel (the
// original TopoVol) or by value (exact boundaries).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/grids/segment_volume.h"
#include "topology/base/base.h"
#include "topology/topology.h"

namespace topovol {

constexpr uint32_t kNoTable = UINT32_MAX;        // the table index of hidden segments and of no segment: none
constexpr uint32_t kMixedLeaf = UINT32_MAX - 1;  // a leaf whose voxels take different tables

// The table a segment's samples take (tableOfSegment: segment id -> table index); kNoSegment none.
inline uint32_t tableOf(const std::vector<uint32_t>& tableOfSegment, uint32_t segment) {
  return segment == kNoSegment ? kNoTable : tableOfSegment[segment];
}

// The voxel nearest to index-space position p (inside the volume's box, give or take
// BrickBvh::kBoxMargin), clamped to the volume.
inline std::array<int64_t, 3> nearestVoxel(const BrickPool& pool, const std::array<double, 3>& p) {
  std::array<int64_t, 3> v;
  for (int a = 0; a < 3; ++a) {
    // p > -1.5, so truncation floors (and is cheaper than floor()).
    const int64_t nearest = static_cast<int64_t>(p[a] + 1.5) - 1;
    v[a] = nearest < 0 ? 0 : (nearest >= pool.dims[a] ? pool.dims[a] - 1 : nearest);
  }
  return v;
}

// The leaf holding voxel v, or -1 if no shown segment has a voxel there.
inline int32_t leafOf(const BrickPool& pool, const std::array<int64_t, 3>& v) {
  return pool.leafIndex[(v[0] >> 3) + pool.leafDims[0] * ((v[1] >> 3) + pool.leafDims[1] * (v[2] >> 3))];
}

// The nearest-voxel rule of the original TopoVol: a sample takes the segment of the voxel nearest
// to it, `v`, which lies in `leaf`.
inline uint32_t nearestVoxelSegment(const BrickPool& pool, uint32_t leaf, const std::array<int64_t, 3>& v) {
  return pool.label(leaf, int(v[0] & 7), int(v[1] & 7), int(v[2] & 7));
}

// Voxel cells a sample in a leaf can lie in, per axis (the leaf's 8 voxels and the one before),
// and per leaf the words of a bit set over them.
constexpr int kCornerCells = kBrickSide + 1;
constexpr int kUniformWords = (kCornerCells * kCornerCells * kCornerCells + 63) / 64;

// Per leaf, kUniformWords words: bit i set where voxel cell i's eight corners all take one table
// (tableOfSegment: segment id -> table), so that a sample there needs no walk.
std::vector<uint64_t> uniformCornerCells(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment);

// The exact rule (Weber et al. 2007): a sample of value f at index-space point p, whose nearest
// voxel lies in `leaf`, takes the segment the hierarchy finds between the corners of the voxel cell
// around p: the corner with the largest value <= f and the one with the smallest value >= f. So
// inside a voxel cell the boundary between two segments is the isosurface at the value of their shared
// node. `block` is the leaf's value block (BrickPool::blockSide()^3) and q the sample's position
// in it (as the marcher computes it for interpolation); `uniform` the leaves' bits from
// uniformCornerCells, which spare the walk where all corners take one table.
template <class T> uint32_t exactSegment(const BrickPool& pool, const SegmentHierarchy& h, const uint64_t* uniform,
                                         uint32_t leaf, const T* block, const std::array<float, 3>& q, float f) {
  const int side = pool.blockSide(), first = pool.border - 1;  // the block index of voxel cell 0
  std::array<int, 3> at, corner;  // the low corner in the value block and in the corner-label block
  for (int a = 0; a < 3; ++a) {
    // Truncation instead of floor(): they differ only below 0, which the clamp maps to 0 either way.
    corner[a] = std::clamp(int(q[a]) - first, 0, kCornerCells - 1);
    at[a] = corner[a] + first;
  }
  const uint32_t* labels = pool.cornerLabels.data() + size_t(leaf) * kCornerBlockSize;
  const int i = corner[0] + kCornerCells * (corner[1] + kCornerCells * corner[2]);
  if ((uniform[size_t(leaf) * kUniformWords + size_t(i >> 6)] >> (i & 63)) & 1)  // any corner will do
    return labels[corner[0] + kCornerBlockSide * (corner[1] + kCornerBlockSide * corner[2])];
  float below = -INFINITY, above = INFINITY;
  uint32_t low = kNoSegment, high = kNoSegment;
  for (int k = 0; k < 8; ++k) {
    const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
    const float v = float(block[(at[0] + dx) + side * ((at[1] + dy) + side * (at[2] + dz))]);
    const uint32_t label =
        labels[(corner[0] + dx) + kCornerBlockSide * ((corner[1] + dy) + kCornerBlockSide * (corner[2] + dz))];
    if (v <= f && v >= below) below = v, low = label;
    if (v >= f && v <= above) above = v, high = label;
  }
  if (low == kNoSegment) return high;  // f outside the corners' values (rounding): the nearer end
  if (high == kNoSegment) return low;
  return segmentOnPath(h, low, high, f, f - below <= above - f ? low : high);
}

// Fills pool.cornerLabels from every voxel's segment id.
void addCornerLabels(BrickPool& pool, const LargeVector<uint32_t>& voxelSegment);

}  // namespace topovol
