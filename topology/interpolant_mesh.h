// The mesh whose merge trees are those of the trilinear interpolant: the grid's vertices with
// their 6 axis neighbours (the interpolant is linear along edges and has no extremum inside a
// face or cell), then the face and body saddles, each joined to the corners its lobes reach.
// Elements 0..n-1 are the voxels, n + j is saddles()[j].
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "topology/grid_mesh.h"
#include "topology/interpolant_saddles.h"
#include "topology/vertex_order.h"

namespace topovol {

class InterpolantMesh {
 public:
  // `vertexOrder` is the voxels' order (sortVertices); each saddle goes between its lower and
  // upper corners, after every voxel of a lower value. A saddle that ties with a corner in a
  // way no order can satisfy (a degenerate cell) is left out.
  InterpolantMesh(const Volume& volume, const VertexOrder& vertexOrder);

  int32_t vertexCount() const { return grid_.vertexCount(); }
  int32_t elementCount() const { return static_cast<int32_t>(rank_.size()); }
  const VertexOrder& order() const { return order_; }          // every element, lowest first
  const LargeVector<int32_t>& ranks() const { return rank_; }  // each element's place in order()
  const std::vector<InterpolantSaddle>& saddles() const { return saddles_; }
  std::vector<InterpolantSaddle> releaseSaddles() && { return std::move(saddles_); }
  double value(int32_t element) const;
  bool precedes(int32_t a, int32_t b) const { return rank_[a] < rank_[b]; }

  // Calls f(u) for each neighbour u of `element` that the upward (join) or downward (split)
  // sweep reaches before it.
  template <bool Upwards, class F> void forEachSwept(int32_t element, F&& f) const {
    const int32_t rank = rank_[element];
    if (element < vertexCount()) {
      grid_.forEachNeighbor<6>(element, [&](int32_t u) {
        if (Upwards ? rank_[u] < rank : rank_[u] > rank) f(u);
      });
      return;
    }
    const InterpolantSaddle& s = saddles_[element - vertexCount()];
    const uint8_t corners = Upwards ? s.lowerCorners : s.upperCorners;
    for (int c = 0; c < 8; ++c)
      if (corners >> c & 1) f(cornerVertex(grid_.dims(), s.baseVertex, c));
  }

 private:
  const Volume& volume_;
  GridMesh grid_;
  std::vector<InterpolantSaddle> saddles_;
  VertexOrder order_;
  LargeVector<int32_t> rank_;
};

}  // namespace topovol
