// The simplified tree's segments as a rooted hierarchy, for assigning a point to its segment by
// value (Weber et al. 2007): root the tree at its lowest node; each segment's parent is the
// segment on the root side of its root-side node, and its range is the values of its two nodes.
// Inside a voxel cell whose corners belong to segments a and b, a value f belongs to the first
// segment on the tree path a -> b whose range holds f: the boundary between two segments is the
// isosurface at the value of the node they share, not a voxel face.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "topology/simplification.h"

namespace topovol {

constexpr uint32_t kNoParent = UINT32_MAX;

struct SegmentHierarchy {
  std::vector<uint32_t> parent;             // by segment; kNoParent at the root
  std::vector<uint32_t> depth;              // segments between it and the root
  std::vector<std::array<float, 2>> range;  // its nodes' values, low and high
  std::vector<float> saddle;                // the value of its root-side node, where it meets its parent
};

SegmentHierarchy segmentHierarchy(const Segmentation& segmentation);

// The value at which segments a and b meet, if they are neighbours in the tree (one the other's
// parent, or siblings at one node); NaN otherwise.
inline float sharedNodeValue(const SegmentHierarchy& h, uint32_t a, uint32_t b) {
  if (h.parent[a] == b) return h.saddle[a];
  if (h.parent[b] == a) return h.saddle[b];
  if (h.parent[a] == h.parent[b] && h.saddle[a] == h.saddle[b]) return h.saddle[a];
  return NAN;
}

// The longest walk segmentOnPath takes: corners of one cell lie a few segments apart, and a bound
// keeps a pathological cell from costing more than a few dozen reads.
constexpr int kMostWalkSteps = 64;

// The segment a value f takes between corner segments a (a corner with value <= f) and b (one with
// value >= f): the first on the tree path from a to b whose range holds f, searching from both
// ends towards their common ancestor; `fallback` if none does within kMostWalkSteps.
inline uint32_t segmentOnPath(const SegmentHierarchy& h, uint32_t a, uint32_t b, float f, uint32_t fallback) {
  auto holds = [&](uint32_t s) { return h.range[s][0] <= f && f <= h.range[s][1]; };
  for (int step = 0; step < kMostWalkSteps; ++step) {
    if (holds(a)) return a;
    if (holds(b)) return b;
    if (a == b) return fallback;
    uint32_t& deeper = h.depth[a] >= h.depth[b] ? a : b;
    if (h.parent[deeper] == kNoParent) return fallback;
    deeper = h.parent[deeper];
  }
  return fallback;
}

}  // namespace topovol
