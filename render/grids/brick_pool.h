// The ray marcher's view of the segment volume. The volume is cut into leaves of 8^3 voxels
// (OpenVDB's leaf nodes); every leaf holding a shown voxel keeps a dense copy of the values around
// it and the segment id of each of its voxels, so that a sample costs plain array reads. A brick is
// one segment's part of one leaf: the box around that segment's voxels in it, which Embree bounds.
//
// Coordinates are index space: voxel (i, j, k) is the point (i, j, k) and owns the box within half
// a voxel of it; the volume spans [-0.5, dims - 0.5] on each axis.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace topovol {

constexpr int kBrickSide = 8;  // OpenVDB's leaf node
constexpr int kLeafVoxels = kBrickSide * kBrickSide * kBrickSide;
constexpr uint32_t kNoSegment = UINT32_MAX;  // a voxel of no shown segment
constexpr int kCornerBlockSide = kBrickSide + 2;
constexpr int kCornerBlockSize = kCornerBlockSide * kCornerBlockSide * kCornerBlockSide;
// Bytes kept past the last 8-bit block, so that a 4-byte load at any value stays in the array (the
// SIMD marcher gathers bytes so).
constexpr int kBlockSlack = 3;

// An axis-aligned box in index space; empty (the default) when lo > hi on some axis.
struct Box3 {
  std::array<float, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};

  bool empty() const { return !(lo[0] <= hi[0] && lo[1] <= hi[1] && lo[2] <= hi[2]); }
  void extend(const std::array<float, 3>& a, const std::array<float, 3>& b) {
    for (int i = 0; i < 3; ++i) lo[i] = std::min(lo[i], a[i]), hi[i] = std::max(hi[i], b[i]);
  }
  bool holds(const Box3& b) const {
    bool in = true;
    for (int i = 0; i < 3; ++i) in &= b.lo[i] >= lo[i] && b.hi[i] <= hi[i];
    return in;
  }
  Box3 intersected(const Box3& b) const {
    Box3 out;
    for (int i = 0; i < 3; ++i) out.lo[i] = std::max(lo[i], b.lo[i]), out.hi[i] = std::min(hi[i], b.hi[i]);
    return out;
  }
  Box3 widened(float by) const {
    Box3 out = *this;
    for (int i = 0; i < 3; ++i) out.lo[i] -= by, out.hi[i] += by;
    return out;
  }
};

struct Leaf {
  std::array<int32_t, 3> origin{0, 0, 0};  // first voxel
};

struct Brick {
  uint32_t leaf = 0;
  uint32_t segment = 0;
  Box3 box;  // the boxes of the segment's voxels in it
  // The values its samples can take (those within one voxel of its voxels): where the segment's
  // transfer function is 0 over them all, the brick is left out of Embree's scene.
  float lo = 0, hi = 0;
  // A reach brick (addReachBricks): the leaf's voxel cells where the exact rule can give the
  // segment between its corners' segments, though none of its voxels lies there.
  bool reach = false;
};

struct BrickPool {
  // Values kept beyond a leaf on each side: 1 for trilinear interpolation anywhere in the leaf's
  // voxels' boxes, 2 when gradients (central differences) are needed too.
  int border = 1;
  std::array<int64_t, 3> dims{0, 0, 0};  // of the volume
  std::vector<Leaf> leaves;
  std::vector<float> values;  // per leaf, blockSide()^3 values, x fastest
  // The same as bytes when every value is an integer in [0, 255] (8-bit scans): exact, and a
  // quarter of the memory traffic; `values` is then empty. kBlockSlack zeros follow the blocks.
  std::vector<uint8_t> bytes8;
  std::vector<uint32_t> labels;  // per leaf, kLeafVoxels segment ids, x fastest (kNoSegment: not shown)
  // For exact boundaries: per leaf, kCornerBlockSide^3 segment ids of every voxel (shown or not)
  // from one before the leaf to one after it (clamped to the volume), x fastest: the corners of
  // every voxel cell a sample in the leaf can lie in. Empty with the voxel rule.
  std::vector<uint32_t> cornerLabels;
  std::vector<Brick> bricks;                 // grouped by segment, in ascending segment order
  std::array<int64_t, 3> leafDims{0, 0, 0};  // leaves along each axis
  std::vector<int32_t> leafIndex;            // per 8^3 region of the volume: its leaf, or -1

  int blockSide() const { return kBrickSide + 2 * border; }
  int64_t blockSize() const { return int64_t{blockSide()} * blockSide() * blockSide(); }
  uint32_t label(uint32_t leaf, int x, int y, int z) const {
    return labels[size_t(leaf) * kLeafVoxels + x + kBrickSide * (y + kBrickSide * z)];
  }
  int64_t bytes() const {
    return int64_t(leaves.size() * sizeof(Leaf) + values.size() * sizeof(float) + bytes8.size() +
                   (labels.size() + cornerLabels.size()) * sizeof(uint32_t) + bricks.size() * sizeof(Brick) +
                   leafIndex.size() * sizeof(int32_t));
  }
};

}  // namespace topovol
