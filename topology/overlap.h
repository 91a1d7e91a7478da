// How the segments of one segmentation overlap the classes of another's segments, voxel by voxel:
// what carries a classification (groups, hidden segments) across a change of tree or threshold.
#pragma once

#include <cstdint>
#include <vector>

#include "topology/simplification.h"

namespace topovol {

// counts[t * classCount + c]: the voxels of segment t of `to` that lie in a segment of `from`
// whose class (classOfFrom[segment], < classCount) is c. Both segmentations are of one volume and
// have their per-voxel labels. Integer counts in parallel: the same for any thread count.
std::vector<int64_t> classOverlap(const Segmentation& from, const std::vector<uint32_t>& classOfFrom,
                                  uint32_t classCount, const Segmentation& to);

}  // namespace topovol
