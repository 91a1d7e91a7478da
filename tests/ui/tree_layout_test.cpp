// The tree widget's layout: on every shared volume at its suggested threshold, no two labels
// overlap, no label crosses an arc but its own, every label stays in the widget, and every node is
// placed inside it (at the window's tree panel size and a larger one).
#include "ui/tree_layout.h"

#include <catch2/catch.hpp>

#include <cstdio>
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
          const bool own = b.ofArc ? b.owner == int32_t(s) : b.owner == arc.lowerNode || b.owner == arc.upperNode;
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
      CHECK(int64_t(l.labels.size()) + l.labelsLeftOut == int64_t(seg.segments.size() + [&] {
              std::vector<char> node(topology.tree.nodes.size(), 0);
              size_t n = 0;
              for (const Segment& arc : seg.segments) n += !node[arc.lowerNode]++ + !node[arc.upperNode]++;
              return n;
            }()));
    }
  }
}
