// From each vertex's arc and the arcs' end vertices to the node-level tree with per-arc statistics.
#include "topology/tree.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace topovol {

namespace {

// Adds the voxels of layers [z0, z1) whose arc `take` accepts to that arc's statistics, statsOf(arc).
template <class T, class Take, class StatsOf>
void addLayerStats(const Tree& tree, const T* values, const Dims& d, int32_t z0, int32_t z1, Take&& take,
                   StatsOf&& statsOf) {
  for (int32_t z = z0; z < z1; ++z) {
    int64_t v = z * d[0] * d[1];
    for (int32_t y = 0; y < d[1]; ++y)
      for (int32_t x = 0; x < d[0]; ++x, ++v) {
        const int32_t arc = tree.vertexArc[v];
        if (!take(arc)) continue;
        RegionStats& s = statsOf(arc);
        const double value = static_cast<double>(values[v]);
        const std::array<int32_t, 3> p{x, y, z};
        if (s.voxelCount++ == 0) {
          s.valueMin = s.valueMax = value;
          s.bboxMin = s.bboxMax = p;
          continue;
        }
        s.valueMin = std::min(s.valueMin, value);
        s.valueMax = std::max(s.valueMax, value);
        for (int a = 0; a < 3; ++a) {
          s.bboxMin[a] = std::min(s.bboxMin[a], p[a]);
          s.bboxMax[a] = std::max(s.bboxMax[a], p[a]);
        }
      }
  }
}

// The most bytes a voxel the copies of the arcs' statistics may take (a noisy field has an arc
// every ten voxels or so: a copy for each of 64 threads would take 300 bytes a voxel). Beyond it,
// scanning by ranges of arcs is the faster way as well (README, "memory by stage").
constexpr double kStatsCopyBytesPerVoxel = 1;

// Per-arc voxel statistics in parallel; min, max and counts do not depend on the order. With few
// arcs, a task a thread over its z-chunk into its own copy, added after (an arc's voxels lie
// close together, and one arc may hold most of them); with many, every task scans all voxels and
// adds only those of its own range of arcs, without a copy.
template <class T> void computeArcStats(Tree& tree, const T* values, const Dims& d) {
  const auto arcs = static_cast<int64_t>(tree.arcs.size());
  const int64_t threads = tbb::this_task_arena::max_concurrency();
  const double copyBytes = double(threads - 1) * double(sizeof(RegionStats)) * double(arcs);
  auto inArcs = [&](int32_t arc) -> RegionStats& { return tree.arcs[arc].stats; };
  if (copyBytes > kStatsCopyBytesPerVoxel * double(d[0]) * double(d[1]) * double(d[2])) {
    const int64_t tasks = std::min(threads, arcs);
    tbb::parallel_for(int64_t(0), tasks, [&](int64_t t) {
      const auto first = int32_t(arcs * t / tasks);
      const auto count = uint32_t(arcs * (t + 1) / tasks - first);
      addLayerStats(tree, values, d, 0, d[2], [&](int32_t arc) { return uint32_t(arc - first) < count; }, inArcs);
    });
    return;
  }
  const int chunks = int(std::min<int64_t>(threads, d[2]));
  std::vector<std::vector<RegionStats>> copies(size_t(chunks - 1));
  auto all = [](int32_t) { return true; };
  tbb::parallel_for(0, chunks, [&](int c) {
    const auto z0 = int32_t(d[2] * c / chunks), z1 = int32_t(d[2] * (c + 1) / chunks);
    if (c == 0) return addLayerStats(tree, values, d, z0, z1, all, inArcs);
    std::vector<RegionStats>& mine = copies[size_t(c - 1)];
    mine.resize(tree.arcs.size());
    addLayerStats(tree, values, d, z0, z1, all, [&](int32_t a) -> RegionStats& { return mine[size_t(a)]; });
  });
  tbb::parallel_for(size_t{0}, tree.arcs.size(), [&](size_t a) {
    for (const auto& copy : copies) tree.arcs[a].stats.add(copy[a]);
  });
}

template <class T> Tree buildTreeOf(TreeType type, LargeVector<int32_t> vertexArc,
                                    const std::vector<std::array<int32_t, 2>>& arcEnds,
                                    const std::vector<std::pair<int32_t, int32_t>>& nodes, const T* values,
                                    const Dims& dims, std::span<const InterpolantSaddle> saddles) {
  const int32_t n = static_cast<int32_t>(vertexArc.size());
  const auto voxels = static_cast<int32_t>(dims[0] * dims[1] * dims[2]);
  auto valueOf = [&](int32_t e) { return e < voxels ? static_cast<double>(values[e]) : saddles[e - voxels].value; };
  Tree tree;
  tree.type = type;
  tree.vertexArc = std::move(vertexArc);
  if (arcEnds.empty()) {
    if (n != 1) throw std::logic_error("buildTree: only a one-vertex volume has no arc");
    tree.nodes.push_back({0, 0, static_cast<double>(values[0]), NodeType::Minimum, 0, 0, 0});
    tree.arcs.push_back({0, 0, {}});
    tree.vertexArc[0] = 0;
    computeArcStats(tree, values, dims);
    return tree;
  }

  tree.nodes.reserve(nodes.size());
  for (const auto& [position, v] : nodes) tree.nodes.push_back({v, position, valueOf(v)});
  // A node's index from its vertex: (vertex, index) pairs by vertex, 8 bytes a node where an
  // array over the vertices would take 4 bytes a vertex.
  std::vector<std::pair<int32_t, int32_t>> byVertex(tree.nodes.size());
  for (int32_t k = 0; k < static_cast<int32_t>(tree.nodes.size()); ++k) byVertex[k] = {tree.nodes[k].vertex, k};
  std::sort(byVertex.begin(), byVertex.end());
  auto nodeOf = [&](int32_t v) {
    return std::lower_bound(byVertex.begin(), byVertex.end(), std::pair(v, INT32_MIN))->second;
  };

  // Arcs by (lower node, upper node), so that ids do not depend on how the tree was built.
  std::vector<std::array<int32_t, 2>> ends(arcEnds.size());
  for (std::size_t a = 0; a < arcEnds.size(); ++a) {
    ends[a] = {nodeOf(arcEnds[a][0]), nodeOf(arcEnds[a][1])};
    ++tree.nodes[ends[a][0]].upDegree;
    ++tree.nodes[ends[a][1]].downDegree;
  }
  byVertex = {};
  for (TreeNode& node : tree.nodes) node.type = classifyNode(node.downDegree, node.upDegree);
  std::vector<int32_t> byEnds(ends.size());
  std::iota(byEnds.begin(), byEnds.end(), 0);
  std::sort(byEnds.begin(), byEnds.end(), [&](int32_t a, int32_t b) { return ends[a] < ends[b]; });
  std::vector<int32_t> newId(ends.size());
  tree.arcs.resize(ends.size());
  for (std::size_t k = 0; k < byEnds.size(); ++k) {
    newId[byEnds[k]] = static_cast<int32_t>(k);
    tree.arcs[k].lowerNode = ends[byEnds[k]][0];
    tree.arcs[k].upperNode = ends[byEnds[k]][1];
  }
  ends = {};
  byEnds = {};
  tbb::parallel_for(int32_t(0), n, [&](int32_t v) { tree.vertexArc[v] = newId[tree.vertexArc[v]]; });
  for (TreeNode& node : tree.nodes) node.arc = tree.vertexArc[node.vertex];
  tree.vertexArc.resize(voxels);  // saddles are no voxels
  computeArcStats(tree, values, dims);
  return tree;
}

}  // namespace

std::vector<int64_t> regularCounts(const Tree& tree, int64_t voxels) {
  // Regular vertices are an arc's voxels but its nodes.
  std::vector<int64_t> out(tree.arcs.size());
  for (std::size_t a = 0; a < tree.arcs.size(); ++a) out[a] = tree.arcs[a].stats.voxelCount;
  for (const TreeNode& node : tree.nodes)
    if (node.vertex < voxels) --out[node.arc];
  return out;
}

Tree buildTree(TreeType type, LargeVector<int32_t> vertexArc, const std::vector<std::array<int32_t, 2>>& arcEnds,
               const std::vector<std::pair<int32_t, int32_t>>& nodes, const Volume& volume,
               std::span<const InterpolantSaddle> saddles) {
  return visitValues(volume, [&](const auto* values) {
    return buildTreeOf(type, std::move(vertexArc), arcEnds, nodes, values, volume.dims, saddles);
  });
}

}  // namespace topovol
