// The join and split sweeps: one union-find sweep over the sorted vertices, run upwards for the
// join tree and downwards for the split tree (libtourtre's ct_sweep).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "topology/base/base.h"
#include "topology/tree_types.h"
#include "topology/vertex_order.h"

namespace topovol {

// A merge tree from one sweep: its arcs, and the arc of every vertex. A node's arc follows
// Tree::vertexArc's rule: a minimum's or join saddle's is the arc above it in a join tree, a
// maximum's or split saddle's the arc below it in a split tree, the root's its arc.
struct MergeTree {
  LargeVector<int32_t> vertexArc;
  std::vector<std::array<int32_t, 2>> arcs;  // lower and upper vertex of each arc
  std::vector<PersistencePair> pairs;        // elder rule: min-saddle (join) or saddle-max (split)
};

// Sweeps the vertices of `volume` in `order` upwards (Join) or downwards (Split), advancing
// `progress` by one unit a vertex. The grid is cut into `slabs` slabs along z (at most one a
// layer; 0: slabCount(volume, 0)), swept side by side; the slabs' trees are then joined along
// their faces. The result is the same for any slab and thread count (pairs sorted as sortPairs
// sorts them). Cost: O(n * 14 * alpha(n)); memory 8 bytes a vertex while it runs.
MergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction,
                         Progress& progress = noProgress(), int slabs = 0);

// How many slabs to sweep `volume` in on `threads` threads (0: the TBB arena's): one a thread,
// but none thinner than a layer or smaller than 2^16 vertices, whose faces would cost more than
// the slab saves.
int slabCount(const Volume& volume, int threads);

class InterpolantMesh;
// The same sweep over the trilinear interpolant's mesh: voxels and saddles, in mesh.order().
MergeTree sweepMergeTree(const InterpolantMesh& mesh, TreeType direction, Progress& progress = noProgress());

}  // namespace topovol
