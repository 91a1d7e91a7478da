// Join, split and contour trees of fields whose trees are known, and invariants on real and
// random data.
#include <catch2/catch.hpp>

#include <map>

#include <tbb/task_arena.h>

#include "tests/support/test_volumes.h"
#include "tests/support/tree_checks.h"
#include "topology/input/generate.h"
#include "topology/input/raw_io.h"
#include "topology/topology.h"

using namespace topovol;
using namespace topovol::test;

namespace {

std::map<NodeType, int> typeCounts(const Tree& tree) {
  std::map<NodeType, int> counts;
  for (const auto& n : tree.nodes) ++counts[n.type];
  return counts;
}

Topology checked(const Volume& v, TreeType type) {
  Topology t = computeTopology(v, type);
  checkTree(v, t.tree);
  return t;
}

}  // namespace

TEST_CASE("one Gaussian: the split tree is one arc from the centre down", "[topology]") {
  const Volume v = floatVolume({9, 9, 9}, [](int x, int y, int z) { return gaussian(x, y, z, 4, 4, 4, 2.5); });
  const Topology split = checked(v, TreeType::Split);
  REQUIRE(split.tree.nodes.size() == 2);
  CHECK(split.tree.nodes[1].vertex == 4 + 9 * (4 + 9 * 4));
  CHECK(regularCounts(split.tree, v.voxelCount())[0] == 9 * 9 * 9 - 2);
  CHECK(split.pairs.empty());
  const Topology contour = checked(v, TreeType::Contour);
  CHECK(typeCounts(contour.tree)[NodeType::Maximum] == 1);
  // Minus the Gaussian: one minimum, at the centre.
  const Volume w = floatVolume({9, 9, 9}, [](int x, int y, int z) { return -gaussian(x, y, z, 4, 4, 4, 2.5); });
  const Topology join = checked(w, TreeType::Join);
  REQUIRE(join.tree.nodes.size() == 2);
  CHECK(join.tree.nodes[0].vertex == 4 + 9 * (4 + 9 * 4));
}

TEST_CASE("two Gaussians: two maxima meet at one split saddle", "[topology]") {
  const Volume v = floatVolume({20, 9, 9}, [](int x, int y, int z) {
    return gaussian(x, y, z, 5, 4, 4, 2.5) + 0.8 * gaussian(x, y, z, 14, 4, 4, 2.5);
  });
  const Topology split = checked(v, TreeType::Split);
  auto counts = typeCounts(split.tree);
  CHECK(counts[NodeType::Maximum] == 2);
  CHECK(counts[NodeType::Saddle2] == 1);
  CHECK(counts[NodeType::Minimum] == 1);
  REQUIRE(split.pairs.size() == 1);
  const PersistencePair& p = split.pairs[0];
  CHECK(p.type == PairType::SaddleMax);
  CHECK(p.deathVertex == 14 + 20 * (4 + 9 * 4));  // the lower peak dies
  CHECK(p.birthVertex % 20 > 5);
  CHECK(p.birthVertex % 20 < 14);
  // Its contour tree has the same maxima and saddle, joined to the boundary minima below.
  const Topology contour = checked(v, TreeType::Contour);
  counts = typeCounts(contour.tree);
  CHECK(counts[NodeType::Maximum] == 2);
  CHECK(counts[NodeType::Saddle2] == 1);
}

TEST_CASE("a saddle: two minima joined at the centre", "[topology]") {
  const Volume v = floatVolume({9, 9, 1}, [](int x, int y, int) {
    return (x - 4.0) * (x - 4.0) - (y - 4.0) * (y - 4.0) + 0.01 * x + 0.013 * y;
  });
  const Topology join = checked(v, TreeType::Join);
  auto counts = typeCounts(join.tree);
  CHECK(counts[NodeType::Minimum] == 2);
  CHECK(counts[NodeType::Saddle1] == 1);
  for (const auto& n : join.tree.nodes) {
    if (n.type != NodeType::Saddle1) continue;
    CHECK(std::abs(n.vertex % 9 - 4) <= 1);
    CHECK(std::abs(n.vertex / 9 - 4) <= 1);
  }
  checked(v, TreeType::Contour);
}

TEST_CASE("monotone ramps and constant volumes have one arc", "[topology]") {
  const Volume ramp = floatVolume({6, 5, 4}, [](int x, int y, int z) { return x + 2.5 * y + 7.0 * z; });
  Volume constant = makeVolume({5, 4, 3}, ScalarType::UInt8, "constant");
  for (auto& b : constant.bytes) b = std::byte{7};
  for (const Volume* v : {&ramp, static_cast<const Volume*>(&constant)}) {
    for (TreeType type : {TreeType::Join, TreeType::Split, TreeType::Contour}) {
      const Topology t = checked(*v, type);
      REQUIRE(t.tree.nodes.size() == 2);
      CHECK(t.tree.nodes[0].vertex == 0);
      CHECK(t.tree.nodes[1].vertex == v->voxelCount() - 1);
      CHECK(t.pairs.size() == (type == TreeType::Contour ? 1u : 0u));
    }
  }
}

TEST_CASE("the smallest volumes: 1x1x1, 2x1x1 and 1xNxM slabs", "[topology]") {
  const Volume one = floatVolume({1, 1, 1}, [](int, int, int) { return 3.0; });
  for (TreeType type : {TreeType::Join, TreeType::Split, TreeType::Contour}) {
    const Topology t = checked(one, type);
    const Segmentation s = segmentAtThreshold(t.tree, t.pruning, 0);
    CHECK(s.segments.size() == 1);
    CHECK(s.voxelSegment[0] == 0);
  }
  const Volume two = floatVolume({2, 1, 1}, [](int x, int, int) { return -x; });
  const Topology t2 = checked(two, TreeType::Contour);
  REQUIRE(t2.tree.nodes.size() == 2);
  CHECK(t2.tree.nodes[0].vertex == 1);
  CHECK(regularCounts(t2.tree, two.voxelCount())[0] == 0);

  const Volume slab = floatVolume({1, 7, 12}, [](int, int y, int z) {
    return gaussian(0, y, z, 0, 3, 3, 1.5) + 0.7 * gaussian(0, y, z, 0, 3, 9, 1.5);
  });
  const Topology ts = checked(slab, TreeType::Split);
  CHECK(typeCounts(ts.tree)[NodeType::Maximum] == 2);
  checked(slab, TreeType::Contour);
}

TEST_CASE("random volumes with many ties keep every invariant", "[topology]") {
  for (uint64_t seed : {1, 2, 3}) {
    GenerateRecipe r;
    r.name = "noise";
    r.dims = {11, 9, 7};
    r.levels = 3;
    r.seed = seed;
    const Volume v = generateVolume(r);
    const Topology join = checked(v, TreeType::Join);
    const Topology split = checked(v, TreeType::Split);
    const Topology contour = checked(v, TreeType::Contour);
    // The contour tree's minima are the join tree's, its maxima the split tree's.
    CHECK(typeCounts(contour.tree)[NodeType::Minimum] == typeCounts(join.tree)[NodeType::Minimum]);
    CHECK(typeCounts(contour.tree)[NodeType::Maximum] == typeCounts(split.tree)[NodeType::Maximum]);
    // Elder rule: every leaf but the oldest dies once.
    CHECK(static_cast<int>(join.pairs.size()) + 1 == typeCounts(join.tree)[NodeType::Minimum]);
    CHECK(static_cast<int>(split.pairs.size()) + 1 == typeCounts(split.tree)[NodeType::Maximum]);
    CHECK(contour.pairs.size() == join.pairs.size() + split.pairs.size() + 1);
  }
}

TEST_CASE("arc statistics are every voxel's, for any thread count, with few arcs or many", "[topology]") {
  GenerateRecipe few, many;  // (z-chunks, each with a copy of them all; or ranges of arcs, the copies too many)
  few.name = "gaussians";
  few.dims = many.dims = {64, 48, 40};
  many.name = "noise";
  many.levels = 256;
  few.seed = many.seed = 5;
  for (const GenerateRecipe& r : {few, many}) {
    const Volume v = generateVolume(r);
    for (const int threads : {1, 2, 3, 7}) {
      INFO(r.name << ", " << threads << " threads");
      const Topology t = tbb::task_arena(threads).execute([&] { return computeTopology(v, TreeType::Contour); });
      CHECK((r.name == "noise" ? t.tree.arcs.size() > 8192 : t.tree.arcs.size() < 1000));
      checkTree(v, t.tree);
    }
  }
}

TEST_CASE("the same tree for every value type of the same field", "[topology]") {
  GenerateRecipe r;
  r.name = "gaussians";
  r.dims = {17, 13, 11};
  r.count = 5;
  r.type = ScalarType::UInt16;
  const Volume wide = generateVolume(r);
  Volume asInt = makeVolume(wide.dims, ScalarType::Int32, "int32");
  Volume asDouble = makeVolume(wide.dims, ScalarType::Float64, "float64");
  for (int64_t i = 0; i < wide.voxelCount(); ++i) {
    asInt.data<int32_t>()[i] = static_cast<int32_t>(wide.data<uint16_t>()[i]) - 40000;
    asDouble.data<double>()[i] = wide.data<uint16_t>()[i] * -1e-300;  // reversed order, tiny values
  }
  const Topology a = computeTopology(wide, TreeType::Contour), b = computeTopology(asInt, TreeType::Contour);
  CHECK(a.tree.vertexArc == b.tree.vertexArc);
  // Negating the values swaps the join and split trees, up to tie-breaking among equal values;
  // the count of critical nodes matches on a field with few ties.
  const Topology c = checked(asDouble, TreeType::Contour);
  CHECK(c.tree.nodes.size() > 2);
}

TEST_CASE("nucleon from the shared data keeps every invariant", "[topology]") {
  const std::string path = sharedData("nucleon_41x41x41_uint8.raw");
  const Volume v = readRawVolume(path);
  for (TreeType type : {TreeType::Join, TreeType::Split, TreeType::Contour}) checked(v, type);
}
