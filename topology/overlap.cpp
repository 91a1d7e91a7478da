// Counting the voxels each new segment shares with each old class.
#include "topology/overlap.h"

#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

namespace topovol {

std::vector<int64_t> classOverlap(const Segmentation& from, const std::vector<uint32_t>& classOfFrom,
                                  uint32_t classCount, const Segmentation& to) {
  const size_t voxels = from.voxelSegment.size();
  if (to.voxelSegment.size() != voxels || classOfFrom.size() != from.segments.size())
    throw std::logic_error("classOverlap: segmentations of different volumes");
  const size_t cells = to.segments.size() * classCount;
  using Counts = std::vector<int64_t>;
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, voxels, 1 << 16), Counts(cells, 0),
      [&](const tbb::blocked_range<size_t>& r, Counts counts) {
        for (size_t v = r.begin(); v < r.end(); ++v)
          ++counts[size_t(to.voxelSegment[v]) * classCount + classOfFrom[from.voxelSegment[v]]];
        return counts;
      },
      [](Counts a, const Counts& b) {
        for (size_t i = 0; i < a.size(); ++i) a[i] += b[i];
        return a;
      });
}

}  // namespace topovol
