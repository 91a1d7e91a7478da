// Which segment a ray sample belongs to. This is the one place that decides it, so that another
// rule (exact boundaries by value) can take its place.
#pragma once

#include <array>
#include <cstdint>

#include "render/brick_pool.h"

namespace topovol {

struct SampleOwner {
  int32_t cell = -1;              // the cell whose value block the sample reads
  uint32_t segment = kNoSegment;  // kNoSegment: no shown segment
};

// The nearest-voxel rule of the original TopoVol: the sample at index-space position p (inside the
// volume's box, give or take BrickBvh::kBoxMargin) takes the segment of the voxel nearest to it.
inline SampleOwner nearestVoxelOwner(const BrickPool& pool, const std::array<double, 3>& p) {
  std::array<int64_t, 3> v;
  for (int a = 0; a < 3; ++a) {
    // p > -1.5, so truncation floors (and is cheaper than floor()).
    const int64_t nearest = static_cast<int64_t>(p[a] + 1.5) - 1;
    v[a] = nearest < 0 ? 0 : (nearest >= pool.dims[a] ? pool.dims[a] - 1 : nearest);
  }
  const int32_t cell =
      pool.cellIndex[(v[0] >> 3) + pool.cellDims[0] * ((v[1] >> 3) + pool.cellDims[1] * (v[2] >> 3))];
  if (cell < 0) return {};
  return {cell, pool.label(uint32_t(cell), int(v[0] & 7), int(v[1] & 7), int(v[2] & 7))};
}

}  // namespace topovol
