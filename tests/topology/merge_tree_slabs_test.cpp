// Sweeps in slabs: the same merge trees (every vertex's arc, the arcs, the pairs) as one sweep of
// the whole grid, for any slab count and thread count, on the shared volumes and on volumes made
// to stress the slabs' faces (ties everywhere, one-layer slabs, a constant field).
#include <catch2/catch.hpp>

#include <tbb/task_arena.h>

#include "tests/support/test_volumes.h"
#include "topology/input/input.h"
#include "topology/merge_tree.h"
#include "topology/topology.h"

using namespace topovol;
using namespace topovol::test;

namespace {

void checkSame(const MergeTree& a, const MergeTree& b) {
  CHECK(a.vertexArc == b.vertexArc);
  CHECK(a.arcs == b.arcs);
  REQUIRE(a.pairs.size() == b.pairs.size());
  bool same = true;
  for (std::size_t i = 0; i < a.pairs.size(); ++i)
    same = same && a.pairs[i].type == b.pairs[i].type && a.pairs[i].birthVertex == b.pairs[i].birthVertex &&
           a.pairs[i].deathVertex == b.pairs[i].deathVertex && a.pairs[i].birthValue == b.pairs[i].birthValue &&
           a.pairs[i].deathValue == b.pairs[i].deathValue;
  CHECK(same);
}

// Both trees of `v` in each slab count against one sweep of the whole grid.
void checkSlabs(const Volume& v, std::initializer_list<int> slabCounts) {
  const VertexOrder order = sortVertices(v);
  for (TreeType direction : {TreeType::Join, TreeType::Split}) {
    const MergeTree whole = sweepMergeTree(v, order, direction, noProgress(), 1);
    for (int slabs : slabCounts) {
      INFO(v.source << ", " << treeTypeName(direction) << " tree, " << slabs << " slabs");
      checkSame(sweepMergeTree(v, order, direction, noProgress(), slabs), whole);
    }
  }
}

}  // namespace

TEST_CASE("slabs give the whole grid's merge trees on made volumes", "[topology]") {
  // Few levels: ties everywhere, broken by vertex id across the faces.
  checkSlabs(randomBytes({9, 7, 12}, 3, 1), {2, 3, 4, 5, 6, 7, 11, 12});
  checkSlabs(randomBytes({13, 11, 10}, 256, 2), {2, 3, 10});
  checkSlabs(randomBytes({1, 1, 9}, 4, 3), {2, 9});
  checkSlabs(randomBytes({5, 1, 6}, 2, 4), {3, 6});
  checkSlabs(floatVolume({10, 9, 8}, [](int, int, int) { return 1.5; }), {2, 8});
  checkSlabs(floatVolume({12, 10, 16}, [](int x, int y, int z) { return std::sin(x * 0.9) * std::cos(y * 0.7 + z * 1.3) + 0.01 * z; }),
             {2, 5, 16});
}

TEST_CASE("slabs are a layer thick at least and 2^16 vertices big at least", "[topology]") {
  CHECK(slabCount(randomBytes({8, 8, 1}, 5, 5), 4) == 1);
  CHECK(slabCount(randomBytes({1, 1, 1}, 5, 5), 7) == 1);
  CHECK(slabCount(randomBytes({64, 64, 48}, 5, 5), 9) == 3);
  CHECK(slabCount(randomBytes({512, 512, 5}, 5, 5), 9) == 5);
  CHECK(slabCount(randomBytes({512, 512, 5}, 5, 5), 2) == 2);
  checkSlabs(randomBytes({1, 1, 1}, 5, 5), {4});
  checkSlabs(randomBytes({6, 5, 1}, 5, 6), {3});
}

TEST_CASE("slabs give the whole grid's merge trees on the shared volumes", "[topology]") {
  for (const char* file : {"bucky_32x32x32_uint8.raw", "fuel_64x64x64_uint8.raw", "hydrogen_atom_128x128x128_uint8.raw",
                           "iron_protein_68x68x68_uint8.raw", "marschner_lobb_41x41x41_uint8.raw",
                           "neghip_64x64x64_uint8.raw", "nucleon_41x41x41_uint8.raw", "silicium_98x34x34_uint8.raw",
                           "tooth_103x94x161_uint8.raw"})
    checkSlabs(readRawVolume(sharedData(file)), {2, 3, 7});
  for (const char* file : {"aneurism_256x256x256_uint8.raw", "bonsai_256x256x256_uint8.raw",
                           "boston_teapot_256x256x178_uint8.raw", "engine_256x256x128_uint8.raw"})
    checkSlabs(readRawVolume(sharedData(file)), {3});
}

TEST_CASE("the contour tree is the same for 1 2 3 and 7 threads (a slab each)", "[topology]") {
  const Volume v = readRawVolume(sharedData("tooth_103x94x161_uint8.raw"));
  auto treeWith = [&](int threads) {
    return tbb::task_arena(threads).execute([&] { return computeTopology(v, TreeType::Contour, MeshConvention::Freudenthal); });
  };
  const Topology one = treeWith(1);
  for (int threads : {2, 3, 7}) {
    INFO(threads << " threads");
    const Topology other = treeWith(threads);
    CHECK(other.tree.vertexArc == one.tree.vertexArc);
    REQUIRE(other.pairs.size() == one.pairs.size());
    bool samePairs = true;
    for (std::size_t i = 0; i < one.pairs.size(); ++i)
      samePairs = samePairs && other.pairs[i].birthVertex == one.pairs[i].birthVertex &&
                  other.pairs[i].deathVertex == one.pairs[i].deathVertex;
    CHECK(samePairs);
    REQUIRE(other.tree.nodes.size() == one.tree.nodes.size());
    bool sameNodes = true;
    for (std::size_t k = 0; k < one.tree.nodes.size(); ++k) sameNodes = sameNodes && other.tree.nodes[k].vertex == one.tree.nodes[k].vertex;
    CHECK(sameNodes);
  }
}
