// The simplified tree's segments as a rooted hierarchy, for assigning a point to its segment by
// value (Weber et al. 2007): root the tree at its lowest node; each segment's parent is the
// segment on the root side of its root-side node, and its range is the values of its two nodes.
// A sample's segment is found on the tree path between the segments of two corners of its voxel
// cell (segmentOnPath; render/segment_rule.h picks the corners).
#pragma once

#include <algorithm>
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

// The segment holding a point of value f, given the segments a and b of two points joined to it
// within its cell by paths that stay at or below f (a) and at or above f (b). The tree path from a
// to b then passes the point where it goes from below f to above: of the path's segments, the one
// after every node below f (in a generic tree those come first). Not simply the first whose range
// holds f: beside a saddle two sibling branches both hold f. `fallback` if the path is longer than
// kMostWalkSteps.
// The tree path between segments a != b: fromA (a, then each parent), the common ancestor
// `meeting` (unless two children meet at one node: siblings, or two segments at the root node),
// fromB reversed. False if it is longer than kMostWalkSteps.
struct TreePath {
  std::array<uint32_t, kMostWalkSteps> fromA, fromB;
  int na = 0, nb = 0;
  bool ancestor = true;
  uint32_t meeting = 0;
};
inline bool treePath(const SegmentHierarchy& h, uint32_t a, uint32_t b, TreePath& p) {
  p.na = p.nb = 0;
  p.ancestor = true;
  while (a != b) {
    if (p.na + p.nb + 2 > kMostWalkSteps) return false;
    const bool climbA = h.depth[a] >= h.depth[b];
    const uint32_t s = climbA ? a : b;
    if (h.parent[s] == kNoParent) {  // both at the root node: they meet there
      p.fromA[p.na++] = a, p.fromB[p.nb++] = b, p.ancestor = false;
      break;
    }
    (climbA ? p.fromA[p.na++] : p.fromB[p.nb++]) = s;
    (climbA ? a : b) = h.parent[s];
  }
  if (p.na > 0 && p.nb > 0 && h.saddle[p.fromA[p.na - 1]] == h.saddle[p.fromB[p.nb - 1]]) p.ancestor = false;
  p.meeting = a;
  return true;
}

inline uint32_t segmentOnPath(const SegmentHierarchy& h, uint32_t a, uint32_t b, float f, uint32_t fallback) {
  if (a == b) return a;
  // Neighbours (most cells): the path crosses their one shared node.
  if (h.parent[a] == b) return h.saddle[a] < f ? b : a;
  if (h.parent[b] == a || (h.parent[a] == h.parent[b] && h.saddle[a] == h.saddle[b])) return h.saddle[b] < f ? b : a;
  TreePath p;
  if (!treePath(h, a, b, p)) return fallback;
  const int na = p.na, nb = p.nb;
  int below = 0;  // the path's nodes below f
  for (int i = 0; i < na; ++i) below += h.saddle[p.fromA[i]] < f;
  for (int i = 0; i < nb; ++i) below += h.saddle[p.fromB[i]] < f;
  if (!p.ancestor && na > 0 && nb > 0 && h.saddle[p.fromA[na - 1]] < f) --below;  // one node, counted twice
  if (below < na) return p.fromA[below];
  below -= na;
  if (p.ancestor && below-- == 0) return p.meeting;
  return p.fromB[std::max(nb - 1 - below, 0)];
}

}  // namespace topovol
