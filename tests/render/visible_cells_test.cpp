// Visible space: a brick's visible box holds every sample of its segment that can be seen.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/grids/segment_volume.h"
#include "render/transfer_table.h"
#include "render/visible_cells.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

TEST_CASE("a brick's visible box holds every sample of its segment that can be visible", "[render]") {
  const Volume v = twoBumps();
  const Segmented seg = segment(v, segmentedScene(v));
  const auto range = valueRange(v);
  const std::vector<TransferTable> tables{TransferTable(ramp(0.4, 1.2, 0.5), range[0], range[1], 1)};
  const std::vector<char> all(seg.segmentation.segments.size(), 1);
  const BrickPool pool = SegmentVolume(v, seg.segmentation, all, 1).bricks(v);
  const std::vector<Box3> boxes =
      visibleSpace(pool, {}, std::vector<uint32_t>(pool.bricks.size(), 0), tables).brickBoxes;
  int tighter = 0, empty = 0;
  for (size_t b = 0; b < boxes.size(); ++b) {
    if (boxes[b].empty()) {
      ++empty;
      continue;
    }
    for (int a = 0; a < 3; ++a) {
      CHECK(boxes[b].lo[a] >= pool.bricks[b].box.lo[a]);
      CHECK(boxes[b].hi[a] <= pool.bricks[b].box.hi[a]);
    }
    tighter += boxes[b].lo != pool.bricks[b].box.lo || boxes[b].hi != pool.bricks[b].box.hi;
  }
  CHECK(tighter > 0);
  CHECK(empty > 0);
  // Points all over the volume, each with its value interpolated from the volume itself and the
  // segment of its nearest voxel: where that can be seen, it lies in that brick's box.
  auto value = [&](int x, int y, int z) {
    auto clamp = [](int i, int64_t n) { return std::clamp<int64_t>(i, 0, n - 1); };
    return double(
        v.data<float>()[clamp(x, v.dims[0]) + v.dims[0] * (clamp(y, v.dims[1]) + v.dims[1] * clamp(z, v.dims[2]))]);
  };
  uint64_t state = 12345;
  auto uniform = [&] {
    return double((state = state * 6364136223846793005u + 1442695040888963407u) >> 11) / double(1ull << 53);
  };
  int visible = 0;
  for (int n = 0; n < 200000; ++n) {
    std::array<double, 3> p;
    std::array<int, 3> i, nearest;
    std::array<double, 3> f;
    for (int a = 0; a < 3; ++a) {
      p[a] = -0.5 + uniform() * double(v.dims[a]);
      i[a] = int(std::floor(p[a]));
      f[a] = p[a] - i[a];
      nearest[a] = std::clamp(int(std::floor(p[a] + 0.5)), 0, int(v.dims[a] - 1));
    }
    double sample = 0;
    for (int k = 0; k < 8; ++k) {
      const int dx = k & 1, dy = (k >> 1) & 1, dz = k >> 2;
      sample += (dx ? f[0] : 1 - f[0]) * (dy ? f[1] : 1 - f[1]) * (dz ? f[2] : 1 - f[2]) *
                value(i[0] + dx, i[1] + dy, i[2] + dz);
    }
    if (!(tables[0].lookup(sample).alpha > 0)) continue;
    ++visible;
    const uint32_t segment =
        seg.segmentation.voxelSegment[nearest[0] + v.dims[0] * (nearest[1] + v.dims[1] * nearest[2])];
    const int32_t leaf =
        pool.leafIndex[nearest[0] / 8 + pool.leafDims[0] * (nearest[1] / 8 + pool.leafDims[1] * (nearest[2] / 8))];
    REQUIRE(leaf >= 0);
    auto brick = std::find_if(pool.bricks.begin(), pool.bricks.end(),
                              [&](const Brick& k) { return k.leaf == uint32_t(leaf) && k.segment == segment; });
    REQUIRE(brick != pool.bricks.end());
    const Box3& box = boxes[brick - pool.bricks.begin()];
    bool inside = !box.empty();
    for (int a = 0; a < 3; ++a) inside = inside && p[a] >= box.lo[a] - 1e-4 && p[a] <= box.hi[a] + 1e-4;
    if (!inside) FAIL("visible sample at " << p[0] << ", " << p[1] << ", " << p[2] << " outside its brick's box");
  }
  CHECK(visible > 10000);
}
