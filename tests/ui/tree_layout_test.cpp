// The tree widget's layout: on every shared volume at its suggested threshold, no two labels
// overlap, no label crosses an arc but its own, every label stays in the widget, and every node is
// placed inside it (at the window's tree panel size and a larger one).
#include "ui/tree_layout.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <set>
#include <filesystem>

#include "tests/support/test_volumes.h"
#include "topology/input/input.h"
#include "topology/threshold_choice.h"
#include "topology/topology.h"

using namespace topovol;

namespace {

// Whether the line from a to b passes through the box's inside (sampled finely: independent of
// the layout's own clipping test).
bool passesThrough(const std::array<float, 2>& a, const std::array<float, 2>& b, const LabelBox& box) {
  for (int i = 0; i <= 400; ++i) {
    const float t = float(i) / 400, x = a[0] + t * (b[0] - a[0]), y = a[1] + t * (b[1] - a[1]);
    if (x > box.lo[0] + 0.5f && x < box.hi[0] - 0.5f && y > box.lo[1] + 0.5f && y < box.hi[1] - 0.5f) return true;
  }
  return false;
}

// Whether arc s is the label's own: its segment's, its node's, or its bundle's (or its root's).
bool ownArc(const TreeLayout& l, const LabelBox& b, const Segmentation& seg, uint32_t s) {
  const Segment& arc = seg.segments[s];
  switch (b.of) {
    case LabelBox::Of::Arc:
      return b.owner == int32_t(s);
    case LabelBox::Of::Node:
      return b.owner == arc.lowerNode || b.owner == arc.upperNode;
    case LabelBox::Of::Bundle: {
      const LeafBundle& bundle = l.bundles[size_t(b.owner)];
      return std::count(bundle.segments.begin(), bundle.segments.end(), s) > 0 || arc.lowerNode == bundle.root ||
             arc.upperNode == bundle.root;
    }
  }
  return false;
}

// The labels a layout has to place: each arc and node not in a bundle, and each bundle's count.
int64_t labelsToPlace(const TreeLayout& l, const Tree& tree, const Segmentation& seg) {
  std::vector<char> bundledArc(seg.segments.size(), 0), bundledNode(tree.nodes.size(), 0);
  for (const LeafBundle& b : l.bundles)
    for (uint32_t s : b.segments) {
      bundledArc[s] = 1;
      for (int32_t n : {seg.segments[s].lowerNode, seg.segments[s].upperNode}) bundledNode[n] = n != b.root;
    }
  std::vector<char> counted(tree.nodes.size(), 0);
  int64_t n = int64_t(l.bundles.size());
  for (uint32_t s = 0; s < seg.segments.size(); ++s) {
    n += !bundledArc[s];
    for (int32_t node : {seg.segments[s].lowerNode, seg.segments[s].upperNode})
      if (!bundledNode[node] && !counted[node]++) ++n;
  }
  return n;
}

}  // namespace

TEST_CASE("tree labels overlap no label and no other arc on the shared volumes", "[ui]") {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(TOPOVOL_SHARED_DIR) + "/data")) {
    if (entry.path().extension() != ".raw") continue;
    const std::string name = entry.path().filename().string();
    INFO(name);
    const Volume volume = readRawVolume(entry.path().string());
    const Topology topology = computeTopology(volume, TreeType::Contour);
    const Segmentation seg = segmentAtThreshold(topology.tree, topology.pruning, suggestedThreshold(topology), true);
    for (const std::array<float, 2> size : {std::array<float, 2>{344, 260}, std::array<float, 2>{600, 420}}) {
      const TreeLayout l = layoutTree(topology.tree, seg, topology.valueRange, size);
      int64_t overlapping = 0, crossing = 0, outside = 0;
      for (size_t i = 0; i < l.labels.size(); ++i) {
        const LabelBox& b = l.labels[i];
        outside += b.lo[0] < 0 || b.lo[1] < 0 || b.hi[0] > size[0] || b.hi[1] > size[1];
        for (size_t j = i + 1; j < l.labels.size(); ++j) overlapping += overlap(b, l.labels[j]);
        for (uint32_t s = 0; s < seg.segments.size(); ++s) {
          const Segment& arc = seg.segments[s];
          const bool own = ownArc(l, b, seg, s);
          if (!own && passesThrough(l.nodeAt[arc.lowerNode], l.nodeAt[arc.upperNode], b)) ++crossing;
        }
      }
      int64_t nodesOutside = 0;
      for (const Segment& arc : seg.segments)
        for (int32_t n : {arc.lowerNode, arc.upperNode})
          nodesOutside += !(l.nodeAt[n][0] >= 0 && l.nodeAt[n][0] <= size[0] && l.nodeAt[n][1] >= 0 &&
                            l.nodeAt[n][1] <= size[1]);
      std::printf("tree layout: %-36s %4zu segments, %.0fx%.0f px: %zu labels, %lld left out\n", name.c_str(),
                  seg.segments.size(), size[0], size[1], l.labels.size(), (long long)l.labelsLeftOut);
      CHECK(overlapping == 0);
      CHECK(crossing == 0);
      CHECK(outside == 0);
      CHECK(nodesOutside == 0);
      CHECK(!l.labels.empty());
      CHECK(int64_t(l.labels.size()) + l.labelsLeftOut == labelsToPlace(l, topology.tree, seg));
    }
  }
}

TEST_CASE("leaves that would come closer than kLeafSpacing are bundled, and zoomed in, fewer are", "[ui]") {
  for (const char* name : {"engine_256x256x128_uint8.raw", "fuel_64x64x64_uint8.raw", "neghip_64x64x64_uint8.raw"}) {
    INFO(name);
    const Volume volume = readRawVolume(test::sharedData(name));
    const Topology topology = computeTopology(volume, TreeType::Contour);
    // 2 % of the range: the window's old default, 1245 segments on engine.
    const Segmentation seg =
        segmentAtThreshold(topology.tree, topology.pruning, absoluteThreshold(topology, 0.02), true);
    std::vector<int> arcs(topology.tree.nodes.size(), 0);
    for (const Segment& s : seg.segments) ++arcs[s.lowerNode], ++arcs[s.upperNode];
    int32_t root = seg.segments[0].lowerNode;  // the layout's root, the lowest node: not a leaf
    for (const Segment& s : seg.segments)
      if (topology.tree.nodes[s.lowerNode].rank < topology.tree.nodes[root].rank) root = s.lowerNode;
    arcs[root] = 0;
    int64_t bundledBefore = -1;
    for (const float zoom : {1.0f, 4.0f}) {
      const std::array<float, 2> size{344 * zoom, 260 * zoom};
      const TreeLayout l = layoutTree(topology.tree, seg, topology.valueRange, size);
      // The leaves (one arc) each at a place, bundled ones at their bundle's.
      std::vector<char> inBundle(topology.tree.nodes.size(), 0);
      int64_t bundled = 0;
      for (const LeafBundle& b : l.bundles) {
        std::set<int32_t> leaves;
        for (uint32_t s : b.segments)
          for (int32_t n : {seg.segments[s].lowerNode, seg.segments[s].upperNode})
            if (n != b.root && arcs[n] == 1) leaves.insert(n), inBundle[n] = 1;
        CHECK(int64_t(leaves.size()) == b.leaves);
        bundled += b.leaves;
      }
      std::set<float> places;
      int64_t leaves = 0;
      for (size_t n = 0; n < arcs.size(); ++n)
        if (arcs[n] == 1) ++leaves, places.insert(l.nodeAt[n][0]);
      float closest = 1e9f;
      for (auto a = places.begin(), b = std::next(a); b != places.end(); ++a, ++b) closest = std::min(closest, *b - *a);
      std::printf(
          "tree bundles: %-30s %4zu segments at %.0fx%.0f px: %lld of %lld leaves in %zu bundles, %zu places "
          "%.1f px apart at least\n",
          name, seg.segments.size(), size[0], size[1], (long long)bundled, (long long)leaves, l.bundles.size(),
          places.size(), closest);
      CHECK(closest >= kLeafSpacing * 0.999f);
      if (bundledBefore > 0) CHECK(bundled < bundledBefore);
      bundledBefore = bundled;
    }
    if (std::string(name).rfind("engine", 0) == 0) CHECK(bundledBefore > 0);  // still some at 4x
  }
}
