// The trilinear mesh convention: saddles inside faces and cells, and trees that keep every
// invariant. (tests/tools/check_trilinear.py compares its pairs with GUDHI on a refined sampling.)
#include <catch2/catch.hpp>

#include <tbb/global_control.h>

#include "tests/support/test_volumes.h"
#include "tests/support/tree_checks.h"
#include "topology/input/generate.h"
#include "topology/input/raw_io.h"
#include "topology/topology.h"

using namespace topovol;
using namespace topovol::test;

namespace {

Topology trilinear(const Volume& v, TreeType type) {
  Topology t = computeTopology(v, type, MeshConvention::Trilinear);
  checkTree(v, t.tree, MeshConvention::Trilinear);
  return t;
}

// The one join-tree saddle of a volume with two minima.
const TreeNode& joinSaddle(const Tree& tree) {
  for (const TreeNode& n : tree.nodes)
    if (n.type == NodeType::Saddle1) return n;
  FAIL("no join saddle");
  return tree.nodes.front();
}

// The trilinear interpolant of a 2x2x2 volume and its gradient, written out here independently
// of the library's coefficient form.
double cellValue(const Volume& v, double x, double y, double z) {
  double f = 0;
  for (int c = 0; c < 8; ++c) {
    const double wx = c & 1 ? x : 1 - x, wy = c & 2 ? y : 1 - y, wz = c & 4 ? z : 1 - z;
    f += wx * wy * wz * v.valueAt(c);
  }
  return f;
}

}  // namespace

TEST_CASE("an ambiguous face: the two low corners meet at the bilinear saddle", "[topology]") {
  // Corners (0,0) = 0, (1,0) = 1, (0,1) = 0.9, (1,1) = 0.2: the diagonals do not mix.
  const Volume face = floatVolume({2, 2, 1}, [](int x, int y, int) {
    return std::array{0.0, 1.0, 0.9, 0.2}[x + 2 * y];
  });
  const Topology t = trilinear(face, TreeType::Join);
  const TreeNode& saddle = joinSaddle(t.tree);
  CHECK(saddle.vertex == 4);  // the first element past the voxels
  // f0 - (f0 - f1)(f0 - f2) / (f0 - f1 - f2 + f3), at ((f0 - f2) / D, (f0 - f1) / D).
  CHECK(saddle.value == Approx(0.9 / 1.7).epsilon(1e-6));
  const auto p = elementPosition(t, face, saddle.vertex);
  CHECK(p[0] == Approx(0.9 / 1.7));
  CHECK(p[1] == Approx(1.0 / 1.7));
  REQUIRE(t.pairs.size() == 1);
  CHECK(t.pairs[0].deathValue == Approx(0.9 / 1.7).epsilon(1e-6));
  // TTK's triangulation joins (1,0) and (0,1) instead: the minima meet at 0.9.
  const Topology f = computeTopology(face, TreeType::Join);
  CHECK(joinSaddle(f.tree).value == Approx(0.9));
  // Both maxima meet at the same saddle in the split tree, and the contour tree holds all four.
  const Topology c = trilinear(face, TreeType::Contour);
  CHECK(c.tree.nodes.size() == 5);
  CHECK(c.tree.nodes[2].type == NodeType::Degenerate);
}

TEST_CASE("a cell whose two low corners meet inside it, through a body saddle", "[topology]") {
  // Low corners (0,0,0) and (1,1,1); no face is ambiguous, so only the cell's interior joins them.
  const std::array<double, 8> corners{0.0, 1.0, 0.9, 0.7, 0.8, 0.75, 0.95, 0.1};
  const Volume cell = floatVolume({2, 2, 2}, [&](int x, int y, int z) { return corners[x + 2 * y + 4 * z]; });
  const Topology t = trilinear(cell, TreeType::Join);
  const TreeNode& saddle = joinSaddle(t.tree);
  CHECK(saddle.vertex >= 8);
  CHECK(saddle.value < 0.7);  // below every high corner: a tunnel the grid's edges do not see
  // It is a critical point of the interpolant: the gradient vanishes there.
  const auto [x, y, z] = elementPosition(t, cell, saddle.vertex);
  for (double coordinate : {x, y, z}) {
    CHECK(coordinate > 0);
    CHECK(coordinate < 1);
  }
  CHECK(cellValue(cell, x, y, z) == Approx(saddle.value).epsilon(1e-6));
  const double h = 1e-5;
  CHECK(std::abs(cellValue(cell, x + h, y, z) - cellValue(cell, x - h, y, z)) / (2 * h) < 1e-4);
  CHECK(std::abs(cellValue(cell, x, y + h, z) - cellValue(cell, x, y - h, z)) / (2 * h) < 1e-4);
  CHECK(std::abs(cellValue(cell, x, y, z + h) - cellValue(cell, x, y, z - h)) / (2 * h) < 1e-4);
  // On TTK's triangulation they meet at 0.8, through the edge (0,0,1)-(1,0,1).
  CHECK(joinSaddle(computeTopology(cell, TreeType::Join).tree).value == Approx(0.8));
  trilinear(cell, TreeType::Contour);
}

TEST_CASE("trilinear trees keep every invariant on random, tied, extreme and small volumes", "[topology]") {
  std::vector<Volume> volumes;
  for (uint64_t seed : {1, 2, 3}) {
    GenerateRecipe r;
    r.name = "noise";
    r.dims = {11, 9, 7};
    r.levels = seed == 1 ? 2 : 5;  // many ties: plateaus and tied faces
    r.seed = seed;
    volumes.push_back(generateVolume(r));
  }
  uint64_t state = 5;
  auto random = [&] {
    return static_cast<double>((state = state * 6364136223846793005ull + 1442695040888963407ull) >> 11) /
           9007199254740992.0;
  };
  volumes.push_back(
      floatVolume({6, 5, 4}, [&](int, int, int) { return random() < 0.5 ? -3.4e38 : 3.4e38 * random(); }));
  volumes.push_back(floatVolume({1, 1, 1}, [](int, int, int) { return 2.0; }));
  volumes.push_back(floatVolume({5, 4, 3}, [](int, int, int) { return 7.0; }));
  volumes.push_back(floatVolume({1, 6, 9}, [&](int, int, int) { return random(); }));
  for (const Volume& v : volumes) {
    const Topology join = trilinear(v, TreeType::Join);
    const Topology split = trilinear(v, TreeType::Split);
    const Topology contour = trilinear(v, TreeType::Contour);
    CHECK(contour.pairs.size() == join.pairs.size() + split.pairs.size() + 1);
    for (const PersistencePair& p : contour.pairs) {
      CHECK(p.birthValue <= p.deathValue);
      CHECK(std::isfinite(p.persistence()));
    }
    const Segmentation s = segmentAtThreshold(contour.tree, contour.pruning, 0);
    checkSegmentation(v, s);
  }
}

TEST_CASE("a mirrored volume has the same trilinear pairs, and TTK's triangulation has a direction", "[topology]") {
  uint64_t state = 11;
  std::vector<double> values(9 * 8 * 7);
  for (double& v : values)
    v = static_cast<double>((state = state * 6364136223846793005ull + 1442695040888963407ull) >> 11);
  const Volume v = floatVolume({9, 8, 7}, [&](int x, int y, int z) { return values[x + 9 * (y + 8 * z)]; });
  const Volume mirrored =
      floatVolume({9, 8, 7}, [&](int x, int y, int z) { return values[(8 - x) + 9 * (y + 8 * z)]; });
  auto pairValues = [](const Volume& volume, MeshConvention mesh) {
    std::vector<std::pair<double, double>> out;
    for (const PersistencePair& p : computeTopology(volume, TreeType::Contour, mesh).pairs)
      out.push_back({p.birthValue, p.deathValue});
    std::sort(out.begin(), out.end());
    return out;
  };
  // The same pairs up to rounding: a saddle's value is computed from its corners in another order.
  const auto a = pairValues(v, MeshConvention::Trilinear), b = pairValues(mirrored, MeshConvention::Trilinear);
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
    worst = std::max({worst, std::abs(a[k].first - b[k].first), std::abs(a[k].second - b[k].second)});
  CHECK(worst <= 1e-12 * 9007199254740992.0);
  CHECK(pairValues(v, MeshConvention::Freudenthal) != pairValues(mirrored, MeshConvention::Freudenthal));
}

TEST_CASE("the trilinear tree does not depend on the thread count", "[topology]") {
  GenerateRecipe r;
  r.name = "noise";
  r.dims = {40, 33, 29};
  r.levels = 7;
  const Volume v = generateVolume(r);
  auto treeWith = [&](int threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return computeTopology(v, TreeType::Contour, MeshConvention::Trilinear);
  };
  const Topology one = treeWith(1), two = treeWith(2);
  CHECK(one.tree.vertexArc == two.tree.vertexArc);
  REQUIRE(one.tree.nodes.size() == two.tree.nodes.size());
  for (std::size_t k = 0; k < one.tree.nodes.size(); ++k) {
    CHECK(one.tree.nodes[k].vertex == two.tree.nodes[k].vertex);
    CHECK(one.tree.nodes[k].value == two.tree.nodes[k].value);
  }
}

// (The merge trees' brute-force subtree checks run on the random volumes above; here the contour
// tree, whose merge would throw on join and split trees that disagree.)
TEST_CASE("nucleon and tooth from the shared data: trilinear trees keep every invariant", "[topology]") {
  for (const char* file : {"nucleon_41x41x41_uint8.raw", "tooth_103x94x161_uint8.raw"}) {
    const Volume v = readRawVolume(sharedData(file));
    const Topology t = trilinear(v, TreeType::Contour);
    checkSegmentation(v, segmentAtThreshold(t.tree, t.pruning, absoluteThreshold(t, 0.02)));
  }
}
