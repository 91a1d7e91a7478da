// Choosing a persistence threshold: one suggested for a volume seen for the first time, and the one
// that leaves about N segments (the window's "about N segments" control).
#pragma once

#include <cstddef>

#include "topology/simplification.h"

namespace topovol {

struct Topology;

// The suggestion keeps at least 2 and at most this many segments (when the tree has that many).
inline constexpr size_t kSuggestedMaxSegments = 40;

// An absolute threshold in the widest gap, on a log scale, between successive pruning keys (the
// persistence at which leaves go) among the thresholds that leave 2 to kSuggestedMaxSegments
// segments: where the persistence curve drops from features to noise. Keys below a thousandth of
// the value range count as that much (noise of zero persistence has no scale). In the gap's
// geometric middle. Deterministic; costs a few dozen segmentations without voxels.
double suggestedThreshold(const Topology& topology);

// The smallest absolute threshold leaving the segment count nearest `count` (ties: more segments).
double thresholdForSegmentCount(const Topology& topology, size_t count);

// How many segments an absolute threshold leaves.
size_t segmentCountAt(const Topology& topology, double threshold);

}  // namespace topovol
