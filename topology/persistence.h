// Persistence diagram and curve of a tree's elder-rule pairs.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "topology/tree_types.h"

namespace topovol {

// Sorts pairs by (type, birth vertex, death vertex), the order files and tests use.
void sortPairs(std::vector<PersistencePair>& pairs);

struct CurvePoint {
  double threshold = 0;   // persistence value
  int64_t pairCount = 0;  // pairs whose persistence is >= threshold
};

// The persistence curve: one point per distinct persistence value, rising thresholds; for t
// between two points the count is that of the next point up. Cost: O(p log p).
std::vector<CurvePoint> persistenceCurve(const std::vector<PersistencePair>& pairs);

}  // namespace topovol
