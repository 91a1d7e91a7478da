// The segments' hierarchy: a tree rooted at the lowest node whose parents share a node with their
// children, and the walk between two segments stopping at the one that holds a value.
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
  // The walk between a peak and any segment stops at the segment holding the value.
  for (uint32_t peak : s.peaks)
    for (uint32_t other = 0; other < segments.size(); ++other) {
      const float above = float(s.saddle + 1e-3), below = float(s.saddle - 1e-3);
      CHECK(segmentOnPath(h, other, peak, above, kNoParent) != kNoParent);
      if (h.range[other][0] <= below && below <= h.range[other][1])
        CHECK(segmentOnPath(h, other, peak, below, 99) == other);
    }
}
