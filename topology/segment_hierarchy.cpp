// Building the segment hierarchy and finding a value's segment along it.
#include "topology/segment_hierarchy.h"

#include <algorithm>

namespace topovol {

SegmentHierarchy segmentHierarchy(const Segmentation& segmentation) {
  const auto& segments = segmentation.segments;
  SegmentHierarchy h;
  h.parent.assign(segments.size(), kNoParent);
  h.depth.assign(segments.size(), 0);
  h.range.resize(segments.size());
  h.saddle.assign(segments.size(), 0.0f);
  if (segments.empty()) return h;
  int32_t nodes = 0;
  for (const Segment& s : segments) nodes = std::max({nodes, s.lowerNode + 1, s.upperNode + 1});
  std::vector<std::vector<uint32_t>> segmentsAt(static_cast<size_t>(nodes));
  uint32_t lowest = 0;
  for (uint32_t s = 0; s < segments.size(); ++s) {
    const double lo = segments[s].lowerValue, hi = segments[s].upperValue;
    h.range[s] = {float(std::min(lo, hi)), float(std::max(lo, hi))};
    segmentsAt[segments[s].lowerNode].push_back(s);
    segmentsAt[segments[s].upperNode].push_back(s);
    if (segments[s].lowerRank < segments[lowest].lowerRank) lowest = s;
  }
  const int32_t root = segments[lowest].lowerNode;
  // Breadth-first from the root node: each node is reached through one segment (a tree), which is
  // the parent of the segments leaving it.
  std::vector<uint32_t> via(static_cast<size_t>(nodes), kNoParent);
  std::vector<char> seen(static_cast<size_t>(nodes), 0);
  std::vector<int32_t> queue{root};
  seen[root] = 1;
  for (size_t next = 0; next < queue.size(); ++next) {
    const int32_t node = queue[next];
    for (uint32_t s : segmentsAt[node]) {
      const int32_t other = segments[s].lowerNode == node ? segments[s].upperNode : segments[s].lowerNode;
      if (seen[other]) continue;
      seen[other] = 1;
      h.parent[s] = via[node];
      h.saddle[s] = float(segments[s].lowerNode == node ? segments[s].lowerValue : segments[s].upperValue);
      h.depth[s] = via[node] == kNoParent ? 0 : h.depth[via[node]] + 1;
      via[other] = s;
      queue.push_back(other);
    }
  }
  return h;
}

}  // namespace topovol
