// The segment volume's pool: blocks are kept as bytes exactly when every value is an integer in
// [0, 255], with one block per leaf either way.
#include "render/grids/segment_volume.h"

#include <catch2/catch.hpp>

#include <cmath>

#include "tests/support/test_volumes.h"
#include "topology/topology.h"

using namespace topovol;
using topovol::test::floatVolume;
using topovol::test::gaussian;

namespace {

BrickPool poolOf(const Volume& v) {
  const Topology t = computeTopology(v, TreeType::Contour);
  const Segmentation s = segmentAtThreshold(t.tree, t.pruning, absoluteThreshold(t, 0.1));
  return SegmentVolume(v, s, std::vector<char>(s.segments.size(), 1), 2).bricks(v);
}

}  // namespace

TEST_CASE("blocks are bytes exactly when every value is a byte", "[grids]") {
  Volume v =
      floatVolume({20, 17, 15}, [](int x, int y, int z) { return std::round(200 * gaussian(x, y, z, 9, 8, 7, 4)); });
  const BrickPool bytes = poolOf(v);
  CHECK(bytes.values.empty());
  CHECK(bytes.bytes8.size() == bytes.leaves.size() * bytes.blockSize() + kBlockSlack);
  v.data<float>()[0] = 0.5f;
  const BrickPool floats = poolOf(v);
  CHECK(floats.bytes8.empty());
  CHECK(floats.values.size() == floats.leaves.size() * floats.blockSize());
  CHECK(floats.leaves.size() == bytes.leaves.size());
}
