// The join and split sweeps: one union-find sweep over the sorted vertices, run upwards for the
// join tree and downwards for the split tree (libtourtre's ct_sweep).
#pragma once

#include <cstdint>
#include <vector>

#include "topology/grid_mesh.h"
#include "topology/large_vector.h"
#include "topology/tree_types.h"
#include "topology/vertex_order.h"

namespace topovol {

// A merge tree augmented with every vertex: each vertex's neighbour towards the root, and, for the
// contour-tree merge, how many children it has and the xor of their ids (which names the child
// when only one is left).
struct AugmentedMergeTree {
  LargeVector<int32_t> parent;      // -1 at the root
  LargeVector<int32_t> childXor;
  LargeVector<uint8_t> childCount;
  std::vector<PersistencePair> pairs;  // elder rule: min-saddle (join) or saddle-max (split)
  int32_t root = -1;                   // global maximum (join) or minimum (split)
};

// Sweeps the vertices of `volume` in `order` upwards (Join) or downwards (Split).
// Cost: O(n * 14 * alpha(n)); memory 14 bytes a vertex while it runs.
AugmentedMergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction);

}  // namespace topovol
