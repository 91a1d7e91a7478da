// The sweeps' progress and cancellation: each element counted once, long work stopping when cancelled.
#include <catch2/catch.hpp>

#include <thread>

#include "tests/support/test_volumes.h"
#include "topology/merge_tree.h"
#include "topology/topology.h"

using namespace topovol;
using namespace topovol::test;

TEST_CASE("a sweep counts every element once", "[topology]") {
  const Volume v =
      floatVolume({17, 9, 5}, [](int x, int y, int z) { return std::sin(x * 0.7) + std::cos(y * z * 0.3); });
  const VertexOrder order = sortVertices(v);
  for (TreeType direction : {TreeType::Join, TreeType::Split}) {
    Progress p;
    p.begin("sweep", v.voxelCount());
    sweepMergeTree(v, order, direction, p);
    CHECK(p.snapshot().done == v.voxelCount());
  }
}

TEST_CASE("cancelled work throws Cancelled at its next check", "[topology]") {
  Progress p;
  p.cancel();
  CHECK_THROWS_AS(p.begin("x"), Cancelled);
  CHECK_THROWS_AS(p.advance(1), Cancelled);
  const Volume v = floatVolume({8, 8, 8}, [](int x, int y, int z) { return x * y - z; });
  CHECK_THROWS_AS(computeTopology(v, TreeType::Contour, MeshConvention::Freudenthal, p), Cancelled);
}

TEST_CASE("a sweep stops part-way when cancelled from another thread", "[topology]") {
  // 2^21 voxels: the sweep checks every 2^16, so a cancel during it stops it before the end.
  const Volume v = floatVolume({128, 128, 128}, [](int x, int y, int z) { return std::sin(x * 0.1) * y + z; });
  const VertexOrder order = sortVertices(v);
  Progress p;
  p.begin("sweep", v.voxelCount());
  std::thread canceller([&] {
    while (p.snapshot().done == 0) std::this_thread::yield();
    p.cancel();
  });
  CHECK_THROWS_AS(sweepMergeTree(v, order, TreeType::Join, p), Cancelled);
  canceller.join();
  CHECK(p.snapshot().done < v.voxelCount());
}
