// Progress reports and cancellation: what a reporter reads, and long work stopping when cancelled.
#include <catch2/catch.hpp>

#include <thread>

#include "tests/topology/test_volumes.h"
#include "topology/merge_tree.h"
#include "topology/topology.h"

using namespace topovol;
using namespace topovol::test;

TEST_CASE("a snapshot and its line say the stage and how much of it is done", "[topology]") {
  Progress p;
  p.begin("join and split sweeps", 200);
  p.advance(90);
  const Progress::Snapshot s = p.snapshot();
  CHECK(s.stage == "join and split sweeps");
  CHECK(s.done == 90);
  CHECK(s.total == 200);
  CHECK(progressText(s).find("join and split sweeps   45 %") == 0);
  p.begin("rendering", 16, "passes");
  p.advance(7);
  CHECK(progressText(p.snapshot()).find("rendering  7/16 passes") == 0);
  p.begin("sorting the values");
  CHECK(progressText(p.snapshot()).find("sorting the values  ") == 0);
  CHECK(progressText(p.snapshot()).find('%') == std::string::npos);
}

TEST_CASE("pause clears the stage and calls the listener before returning", "[topology]") {
  Progress p;
  int calls = 0;
  p.setPauseListener([&] { ++calls; });
  p.begin("segmenting");
  p.pause();
  CHECK(calls == 1);
  CHECK(p.snapshot().stage.empty());
}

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
