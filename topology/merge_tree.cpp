// Join and split sweeps: the whole grid in one sweep, the grid in slabs (merge_tree_slabs.cpp), or
// the trilinear interpolant's mesh.
#include "topology/merge_tree.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <tbb/task_arena.h>

#include "topology/interpolant_mesh.h"
#include "topology/merge_sweep.h"
#include "topology/persistence.h"

namespace topovol {

namespace {

// The whole graph in one sweep over `vo`.
template <bool Upwards, class Graph> MergeTree sweepWhole(const Graph& graph, const VertexOrder& vo, Progress& progress) {
  const int64_t n = graph.elementCount();
  MergeTree t;
  t.vertexArc.resize(n);
  auto inOrder = [&](auto&& visit) {
    if (Upwards)
      for (int64_t i = 0; i < n; ++i) visit(vo.order[i]);
    else
      for (int64_t i = n - 1; i >= 0; --i) visit(vo.order[i]);
  };
  sweep::SweptTree swept = sweep::sweepGraph<Upwards>(graph, inOrder, t.vertexArc.data(), progress);
  t.arcs = std::move(swept.arcs);
  t.pairs = std::move(swept.pairs);
  sweep::finish(t, Upwards);
  return t;
}

template <class Graph>
MergeTree sweepWholeIn(TreeType direction, const Graph& graph, const VertexOrder& order, Progress& progress) {
  return direction == TreeType::Join ? sweepWhole<true>(graph, order, progress) : sweepWhole<false>(graph, order, progress);
}

void requireMergeTree(TreeType direction) {
  if (direction == TreeType::Contour) throw std::logic_error("sweepMergeTree: the direction must be Join or Split");
}

// slabCount's smallest slab.
constexpr int64_t kLeastSlabVertices = int64_t(1) << 16;

}  // namespace

void sweep::finish(MergeTree& tree, bool upwards) {
  if (!upwards)
    for (auto& a : tree.arcs) std::swap(a[0], a[1]);
  sortPairs(tree.pairs);
}

int slabCount(const Volume& volume, int threads) {
  if (threads <= 0) threads = tbb::this_task_arena::max_concurrency();
  const int64_t most = std::min<int64_t>(volume.dims[2], volume.voxelCount() / kLeastSlabVertices);
  return int(std::clamp<int64_t>(threads, 1, std::max<int64_t>(1, most)));
}

MergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction, Progress& progress,
                         int slabs) {
  requireMergeTree(direction);
  slabs = slabs > 0 ? int(std::min<int64_t>(slabs, volume.dims[2])) : slabCount(volume, 0);
  if (slabs > 1) return sweep::sweepInSlabs(volume, order, direction == TreeType::Join, slabs, progress);
  return visitValues(volume, [&](const auto* values) {
    return sweepWholeIn(direction, sweep::FreudenthalGraph(volume.dims, values), order, progress);
  });
}

MergeTree sweepMergeTree(const InterpolantMesh& mesh, TreeType direction, Progress& progress) {
  requireMergeTree(direction);
  return sweepWholeIn(direction, mesh, mesh.order(), progress);
}

}  // namespace topovol
