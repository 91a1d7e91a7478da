// One total order over voxels and saddles.
#include "topology/interpolant_mesh.h"

#include <algorithm>

#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

namespace topovol {

namespace {

// A saddle's place in the order: by value, then just after the latest of its lower corners
// (`anchor`, a voxel rank), then by index. A voxel of rank g sorts as (value, 2g), a saddle as
// (value, 2 anchor + 1), so every lower corner precedes it.
struct SaddleKey {
  double value;
  int32_t anchor, index;
  bool operator<(const SaddleKey& o) const {
    return value < o.value || (value == o.value && (anchor < o.anchor || (anchor == o.anchor && index < o.index)));
  }
};

}  // namespace

InterpolantMesh::InterpolantMesh(const Volume& volume, const VertexOrder& vertexOrder)
    : volume_(volume), grid_(volume.dims) {
  const int32_t n = grid_.vertexCount();
  std::vector<InterpolantSaddle> found = findInterpolantSaddles(volume);
  // The voxels' ranks first, in the array that later holds every element's.
  rank_.resize(static_cast<std::size_t>(n) + found.size());
  LargeVector<int32_t>& voxelRank = rank_;
  tbb::parallel_for(int32_t(0), n, [&](int32_t g) { voxelRank[vertexOrder.order[g]] = g; });

  std::vector<SaddleKey> keys;
  keys.reserve(found.size());
  for (int32_t j = 0; j < static_cast<int32_t>(found.size()); ++j) {
    const InterpolantSaddle& s = found[j];
    int32_t anchor = -1;
    for (int c = 0; c < 8; ++c)
      if (s.lowerCorners >> c & 1) anchor = std::max(anchor, voxelRank[cornerVertex(volume.dims, s.baseVertex, c)]);
    // An upper corner of the saddle's very value must come after the anchor, or it would sort first.
    bool fits = true;
    for (int c = 0; c < 8; ++c) {
      const int32_t w = cornerVertex(volume.dims, s.baseVertex, c);
      if (s.upperCorners >> c & 1 && volume.valueAt(w) == s.value && voxelRank[w] < anchor) fits = false;
    }
    if (fits) keys.push_back({s.value, anchor, j});
  }
  tbb::parallel_sort(keys.begin(), keys.end());
  saddles_.reserve(keys.size());
  for (const SaddleKey& k : keys) saddles_.push_back(found[k.index]);

  // Merge the voxels' order with the saddles'.
  const auto m = static_cast<int32_t>(saddles_.size());
  order_.order.resize(static_cast<std::size_t>(n) + m);
  rank_.resize(static_cast<std::size_t>(n) + m);  // overwritten below, after the keys were taken
  int32_t g = 0, j = 0;
  for (int32_t position = 0; position < n + m; ++position) {
    bool voxelFirst = j == m;
    if (!voxelFirst && g < n) {
      const double value = volume.valueAt(vertexOrder.order[g]);
      voxelFirst = value < keys[j].value || (value == keys[j].value && g <= keys[j].anchor);
    }
    const int32_t element = voxelFirst ? vertexOrder.order[g++] : n + j++;
    order_.order[position] = element;
    rank_[element] = position;
  }
}

double InterpolantMesh::value(int32_t element) const {
  return element < vertexCount() ? volume_.valueAt(element) : saddles_[element - vertexCount()].value;
}

}  // namespace topovol
