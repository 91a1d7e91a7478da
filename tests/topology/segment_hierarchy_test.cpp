// The segments' hierarchy: a tree rooted at the lowest node whose parents share a node with their
// children, and the walk between two segments finding where their tree path crosses a value.
#include "topology/segment_hierarchy.h"

#include <catch2/catch.hpp>

#include "tests/support/test_volumes.h"
#include "topology/topology.h"

using namespace topovol;
using topovol::test::floatVolume;
using topovol::test::gaussian;

namespace {

// Two bumps at 3 % persistence: the peaks' segments meet the rest at one saddle.
struct Setup {
  Volume volume = floatVolume({40, 30, 28}, [](int x, int y, int z) {
    return gaussian(x, y, z, 13, 15, 14, 6) + 0.8 * gaussian(x, y, z, 27, 16, 13, 5);
  });
  Topology topology = computeTopology(volume, TreeType::Contour);
  Segmentation segmentation = segmentAtThreshold(topology.tree, topology.pruning, absoluteThreshold(topology, 0.03));
  double saddle = 0;
  std::vector<uint32_t> peaks;
  Setup() {
    for (uint32_t s = 0; s < segmentation.segments.size(); ++s)
      if (segmentation.segments[s].upperType == NodeType::Maximum) {
        peaks.push_back(s);
        saddle = segmentation.segments[s].lowerValue;
      }
  }
};

}  // namespace

TEST_CASE("the segment hierarchy is a tree rooted at the lowest node", "[topology]") {
  const Setup s;
  const SegmentHierarchy h = segmentHierarchy(s.segmentation);
  const auto& segments = s.segmentation.segments;
  REQUIRE(h.parent.size() == segments.size());
  int roots = 0;
  for (uint32_t id = 0; id < segments.size(); ++id) {
    CHECK(h.range[id][0] <= h.range[id][1]);
    if (h.parent[id] == kNoParent) {
      ++roots;
      CHECK(h.depth[id] == 0);
      continue;
    }
    const Segment &a = segments[id], &p = segments[h.parent[id]];
    CHECK(h.depth[id] == h.depth[h.parent[id]] + 1);
    const bool shareNode = a.lowerNode == p.lowerNode || a.lowerNode == p.upperNode || a.upperNode == p.lowerNode ||
                           a.upperNode == p.upperNode;
    CHECK(shareNode);
  }
  CHECK(roots >= 1);
  // Between a peak and its parent a value above their saddle lies in the peak, one below in the
  // parent; and the walk from any segment to a peak ends.
  for (uint32_t peak : s.peaks) {
    const float above = float(s.saddle + 1e-3), below = float(s.saddle - 1e-3);
    CHECK(segmentOnPath(h, h.parent[peak], peak, above, kNoParent) == peak);
    CHECK(segmentOnPath(h, h.parent[peak], peak, below, kNoParent) == h.parent[peak]);
    for (uint32_t other = 0; other < segments.size(); ++other)
      CHECK(segmentOnPath(h, other, peak, above, kNoParent) != kNoParent);
  }
}

TEST_CASE("a value's segment is where the tree path between two corners' segments crosses it", "[topology]") {
  // P [0, 0.5] at the root; red [0.5, 1] and blue [0.5, 0.8] above it at one saddle (0.5); a
  // branch [0.3, 0.45] on P at 0.3.
  SegmentHierarchy h;
  h.parent = {kNoParent, 0, 0, 0};
  h.depth = {0, 1, 1, 1};
  h.range = {{{0, 0.5f}}, {{0.5f, 1}}, {{0.5f, 0.8f}}, {{0.3f, 0.45f}}};
  h.saddle = {0, 0.5f, 0.5f, 0.3f};
  const uint32_t P = 0, red = 1, blue = 2, branch = 3;
  // A point at 0.6 joined to a red corner below it (0.55) and a blue corner above it lies in blue,
  // though red's range holds 0.6 too: the path red -> blue goes through the saddle, below 0.6.
  CHECK(segmentOnPath(h, red, blue, 0.6f, kNoParent) == blue);
  CHECK(segmentOnPath(h, blue, red, 0.6f, kNoParent) == red);
  CHECK(segmentOnPath(h, P, blue, 0.6f, kNoParent) == blue);
  CHECK(segmentOnPath(h, P, blue, 0.4f, kNoParent) == P);
  CHECK(segmentOnPath(h, red, red, 0.7f, kNoParent) == red);
  // Through the common ancestor: branch -> (0.3) -> P -> (0.5) -> blue.
  CHECK(segmentOnPath(h, branch, blue, 0.4f, kNoParent) == P);
  CHECK(segmentOnPath(h, branch, blue, 0.6f, kNoParent) == blue);
  CHECK(segmentOnPath(h, branch, red, 0.35f, kNoParent) == P);
}
