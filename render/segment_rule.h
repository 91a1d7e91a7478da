// Which segment a ray sample belongs to. This is the one place that decides it, so that another
// rule (exact boundaries by value) can take its place.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "render/brick_pool.h"

namespace topovol {

struct SampleOwner {
  int32_t cell = -1;              // the cell whose value block the sample reads
  uint32_t segment = kNoSegment;  // kNoSegment: no shown segment
};

// The nearest-voxel rule of the original TopoVol: the sample takes the segment of the voxel
// nearest to it. `openCells` are the cells of the bricks whose boxes hold the sample; the nearest
// voxel lies in one of them unless it belongs to no visible brick.
inline SampleOwner nearestVoxelOwner(const BrickPool& pool, const std::array<double, 3>& p, const uint32_t* openCells,
                                     int count) {
  std::array<int64_t, 3> v;
  for (int a = 0; a < 3; ++a) {
    // p >= -0.5 - kBoxMargin inside any box, so truncation floors (and is cheaper than floor()).
    const int64_t nearest = static_cast<int64_t>(p[a] + 1.5) - 1;
    v[a] = nearest < 0 ? 0 : (nearest >= pool.dims[a] ? pool.dims[a] - 1 : nearest);
  }
  for (int i = 0; i < count; ++i) {
    const BrickCell& c = pool.cells[openCells[i]];
    const int64_t x = v[0] - c.origin[0], y = v[1] - c.origin[1], z = v[2] - c.origin[2];
    if (x >= 0 && x < kBrickSide && y >= 0 && y < kBrickSide && z >= 0 && z < kBrickSide)
      return {int32_t(openCells[i]), pool.label(openCells[i], int(x), int(y), int(z))};
  }
  return {};
}

}  // namespace topovol
