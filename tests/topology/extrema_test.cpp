// The extrema count that bounds the trees' arcs before the sweeps: it equals the leaves of the join
// and split trees the sweeps build (a merge tree's leaves are the mesh's minima or maxima), the
// arcs are at most two a leaf, and the count is the same for any thread count.
#include <catch2/catch.hpp>

#include <set>

#include <tbb/task_arena.h>

#include "tests/support/test_volumes.h"
#include "topology/extrema.h"
#include "topology/merge_tree.h"

using namespace topovol;
using namespace topovol::test;

namespace {

// A merge tree's leaves: the arc ends where no other arc continues (the lower ends of a join
// tree, whose arcs run upwards to the root; the upper ends of a split tree).
int64_t leavesOf(const MergeTree& tree, TreeType direction) {
  std::set<int32_t> continued;
  for (const auto& arc : tree.arcs) continued.insert(direction == TreeType::Join ? arc[1] : arc[0]);
  int64_t leaves = 0;
  for (const auto& arc : tree.arcs) leaves += !continued.count(direction == TreeType::Join ? arc[0] : arc[1]);
  return leaves;
}

void checkAgainstTrees(const Volume& v) {
  INFO(v.source << " " << v.dims[0] << "x" << v.dims[1] << "x" << v.dims[2]);
  const ExtremaCount count = countExtrema(v);
  const VertexOrder order = sortVertices(v);
  const MergeTree join = sweepMergeTree(v, order, TreeType::Join), split = sweepMergeTree(v, order, TreeType::Split);
  CHECK(count.minima == leavesOf(join, TreeType::Join));
  CHECK(count.maxima == leavesOf(split, TreeType::Split));
  CHECK(int64_t(join.arcs.size()) <= 2 * count.minima);
  CHECK(int64_t(split.arcs.size()) <= 2 * count.maxima);
  for (int threads : {1, 3, 7}) {
    const ExtremaCount again = tbb::task_arena(threads).execute([&] { return countExtrema(v); });
    CHECK(again.minima == count.minima);
    CHECK(again.maxima == count.maxima);
  }
}

}  // namespace

TEST_CASE("the extrema are the merge trees' leaves, and bound their arcs", "[topology]") {
  checkAgainstTrees(randomBytes({13, 11, 10}, 256, 2));  // noise: an extremum every few voxels
  checkAgainstTrees(randomBytes({9, 7, 12}, 3, 1));      // ties everywhere, broken by vertex id
  checkAgainstTrees(randomBytes({1, 1, 9}, 4, 3));
  checkAgainstTrees(randomBytes({6, 5, 1}, 2, 4));
  checkAgainstTrees(floatVolume({20, 18, 16}, [](int x, int y, int z) { return std::sin(x * 0.9) * std::cos(y * 0.7 + z); }));
  checkAgainstTrees(floatVolume({4, 3, 2}, [](int, int, int) { return 7.0; }));  // constant: one of each
  checkAgainstTrees(readRawVolume(sharedData("tooth_103x94x161_uint8.raw")));
}

TEST_CASE("one voxel is a minimum and a maximum", "[topology]") {
  const ExtremaCount count = countExtrema(floatVolume({1, 1, 1}, [](int, int, int) { return 1.0; }));
  CHECK(count.minima == 1);
  CHECK(count.maxima == 1);
}
