// Simplification by persistence: thresholds at the extremes, the elder-rule counts, stable ids,
// connected segments, and re-simplification without recomputing the tree.
#include <catch2/catch.hpp>

#include <algorithm>

#include "tests/support/test_volumes.h"
#include "tests/support/tree_checks.h"
#include "topology/input/generate.h"
#include "topology/input/raw_io.h"

using namespace topovol;
using namespace topovol::test;

namespace {

int64_t pairsAtLeast(const std::vector<PersistencePair>& pairs, double t) {
  return std::count_if(pairs.begin(), pairs.end(), [t](const PersistencePair& p) { return p.persistence() >= t; });
}

int64_t endsOfType(const Segmentation& s, NodeType type) {
  std::vector<int32_t> nodes;
  for (const Segment& seg : s.segments) {
    if (seg.lowerType == type) nodes.push_back(seg.lowerNode);
    if (seg.upperType == type) nodes.push_back(seg.upperNode);
  }
  std::sort(nodes.begin(), nodes.end());
  return std::unique(nodes.begin(), nodes.end()) - nodes.begin();
}

Volume testVolumes(int which) {
  if (which == 0) return readRawVolume(sharedData("nucleon_41x41x41_uint8.raw"));
  GenerateRecipe r;
  r.name = which == 1 ? "gaussians" : "noise";
  r.dims = {23, 19, 17};
  r.count = 12;
  r.noise = 0.05;
  r.levels = 5;
  r.type = which == 1 ? ScalarType::Float32 : ScalarType::UInt8;
  return generateVolume(r);
}

}  // namespace

TEST_CASE("threshold 0 changes nothing, and above the range one segment is left", "[topology]") {
  for (int which = 0; which < 3; ++which) {
    const Volume v = testVolumes(which);
    for (TreeType type : {TreeType::Join, TreeType::Split, TreeType::Contour}) {
      const Topology t = computeTopology(v, type);
      const Segmentation none = segmentAtThreshold(t.tree, t.pruning, 0);
      REQUIRE(none.segments.size() == t.tree.arcs.size());
      for (std::size_t a = 0; a < t.tree.arcs.size(); ++a) CHECK(none.arcSegment[a] == static_cast<int32_t>(a));
      const double range = t.valueRange[1] - t.valueRange[0];
      const Segmentation all = segmentAtThreshold(t.tree, t.pruning, range * 1.01 + 1);
      REQUIRE(all.segments.size() == 1);
      if (type == TreeType::Contour) {  // the global branch
        CHECK(t.tree.nodes[all.segments[0].lowerNode].vertex == t.tree.nodes.front().vertex);
        CHECK(t.tree.nodes[all.segments[0].upperNode].vertex == t.tree.nodes.back().vertex);
      }
      checkSegmentation(v, all);
    }
  }
}

TEST_CASE("merge trees keep one leaf per pair at least as persistent as the threshold", "[topology]") {
  for (int which = 0; which < 3; ++which) {
    const Volume v = testVolumes(which);
    const Topology join = computeTopology(v, TreeType::Join);
    const Topology split = computeTopology(v, TreeType::Split);
    const double range = join.valueRange[1] - join.valueRange[0];
    for (double f : {0.0, 0.001, 0.01, 0.03, 0.1, 0.3, 0.7}) {
      const double t = f * range;
      const Segmentation js = segmentAtThreshold(join.tree, join.pruning, t);
      const Segmentation ss = segmentAtThreshold(split.tree, split.pruning, t);
      CHECK(endsOfType(js, NodeType::Minimum) == 1 + pairsAtLeast(join.pairs, t));
      CHECK(endsOfType(ss, NodeType::Maximum) == 1 + pairsAtLeast(split.pairs, t));
    }
  }
}

TEST_CASE("segments are stable, fewer as the threshold rises, and merge-tree segments nest", "[topology]") {
  for (int which = 0; which < 3; ++which) {
    const Volume v = testVolumes(which);
    for (TreeType type : {TreeType::Join, TreeType::Split, TreeType::Contour}) {
      const Topology t = computeTopology(v, type);
      const double range = t.valueRange[1] - t.valueRange[0];
      std::size_t previous = t.tree.arcs.size() + 1;
      for (double f : {0.0, 0.002, 0.02, 0.05, 0.2, 0.5}) {
        const Segmentation s = segmentAtThreshold(t.tree, t.pruning, f * range);
        CHECK(s.segments.size() <= previous);
        previous = s.segments.size();
        checkSegmentation(v, s);
        if (type != TreeType::Contour && which != 0)
          checkSubtreesConnected(v.dims, type, s.voxelSegment, segmentEnds(s));
        // The same threshold gives the same ids, with or without per-voxel labels.
        const Segmentation again = segmentAtThreshold(t.tree, t.pruning, f * range, false);
        CHECK(again.arcSegment == s.arcSegment);
        CHECK(again.voxelSegment.empty());
        CHECK(segmentCount(t.pruning, f * range) == int32_t(s.segments.size()));
        // Segmenting once, over the tree's own arcs, gives the same and takes them.
        Tree tree = t.tree;
        const Segmentation once = segmentOnce(tree, t.pruning, f * range);
        CHECK(tree.vertexArc.empty());
        CHECK(once.voxelSegment == s.voxelSegment);
        CHECK(once.arcSegment == s.arcSegment);
        REQUIRE(once.segments.size() == s.segments.size());
        for (size_t k = 0; k < s.segments.size(); ++k) {
          CHECK(once.segments[k].lowerNode == s.segments[k].lowerNode);
          CHECK(once.segments[k].upperNode == s.segments[k].upperNode);
          CHECK(once.segments[k].stats.voxelCount == s.segments[k].stats.voxelCount);
        }
      }
    }
  }
}

TEST_CASE("segment histograms count each voxel once", "[topology]") {
  const Volume v = testVolumes(0);
  const Topology t = computeTopology(v, TreeType::Contour);
  const Segmentation s = segmentAtThreshold(t.tree, t.pruning, 20);
  const int bins = 16;
  const auto h = segmentHistograms(v, s, bins, t.valueRange[0], t.valueRange[1]);
  REQUIRE(h.size() == s.segments.size() * bins);
  for (std::size_t k = 0; k < s.segments.size(); ++k) {
    int64_t sum = 0;
    for (int b = 0; b < bins; ++b) sum += h[k * bins + b];
    CHECK(sum == s.segments[k].stats.voxelCount);
  }
}

TEST_CASE("the suggested threshold keeps the bumps of a noisy field and drops its noise", "[topology]") {
  // Five bumps of heights 1 to 0.6 over noise of amplitude 0.01: the split tree's maxima above the
  // suggested threshold are the five bumps.
  const double centres[5][3] = {{8, 8, 8}, {24, 8, 10}, {8, 24, 20}, {24, 24, 26}, {16, 16, 16}};
  uint32_t state = 12345;
  auto noise = [&] {
    state = state * 1664525u + 1013904223u;
    return 0.01 * double(state >> 8) / double(1 << 24);
  };
  const Volume v = floatVolume({32, 32, 32}, [&](int x, int y, int z) {
    double f = noise();
    for (int b = 0; b < 5; ++b)
      f = std::max(f, (1 - 0.1 * b) * gaussian(x, y, z, centres[b][0], centres[b][1], centres[b][2], 3));
    return f;
  });
  const Topology t = computeTopology(v, TreeType::Split);
  REQUIRE(t.pairs.size() > 50);  // the noise's maxima
  const double suggested = suggestedThreshold(t);
  const Segmentation s = segmentAtThreshold(t.tree, t.pruning, suggested, false);
  CHECK(endsOfType(s, NodeType::Maximum) == 5);
  CHECK(segmentCountAt(t, suggested) == s.segments.size());
}

TEST_CASE("a threshold for about N segments leaves the count nearest N", "[topology]") {
  const Topology t = computeTopology(testVolumes(1), TreeType::Contour);
  // Every count a threshold can give, from the distinct pruning keys (and beyond the largest).
  std::vector<double> keys{0};
  for (const PruningEvent& e : t.pruning.events) keys.push_back(std::nextafter(e.key, 1e300));
  std::vector<size_t> possible;
  for (double k : keys) possible.push_back(segmentCountAt(t, k));
  for (size_t n = 1; n <= 60; ++n) {
    const size_t got = segmentCountAt(t, thresholdForSegmentCount(t, n));
    size_t best = possible[0];
    for (size_t c : possible)
      if (std::abs(double(c) - double(n)) < std::abs(double(best) - double(n))) best = c;
    INFO("asked for " << n);
    CHECK(std::abs(double(got) - double(n)) == std::abs(double(best) - double(n)));
  }
}
