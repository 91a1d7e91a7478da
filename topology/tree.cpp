// From an augmented tree (an edge per vertex) to nodes, arcs and each vertex's arc.
#include "topology/tree.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include <atomic>

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

namespace topovol {

void RegionStats::add(const RegionStats& o) {
  if (o.voxelCount == 0) return;
  if (voxelCount == 0) {
    *this = o;
    return;
  }
  voxelCount += o.voxelCount;
  valueMin = std::min(valueMin, o.valueMin);
  valueMax = std::max(valueMax, o.valueMax);
  for (int a = 0; a < 3; ++a) {
    bboxMin[a] = std::min(bboxMin[a], o.bboxMin[a]);
    bboxMax[a] = std::max(bboxMax[a], o.bboxMax[a]);
  }
}

namespace {

// Per-arc voxel statistics, z-slabs in parallel (min, max and counts do not depend on the order).
template <class T> void computeArcStats(Tree& tree, const T* values, const Dims& d) {
  using Stats = std::vector<RegionStats>;
  tbb::combinable<Stats> partial([&] { return Stats(tree.arcs.size()); });
  {
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, static_cast<int32_t>(d[2])), [&](const auto& zs) {
      Stats& stats = partial.local();
      for (int32_t z = zs.begin(); z < zs.end(); ++z) {
        int64_t v = z * d[0] * d[1];
        for (int32_t y = 0; y < d[1]; ++y)
          for (int32_t x = 0; x < d[0]; ++x, ++v) {
            RegionStats& s = stats[tree.vertexArc[v]];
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
    });
  }
  partial.combine_each([&](const Stats& stats) {
    for (std::size_t a = 0; a < stats.size(); ++a) tree.arcs[a].stats.add(stats[a]);
  });
}

// Fixed chunks over the vertices keep every parallel pass's output order independent of threads.
constexpr int kChunks = 64;
template <class F> void forEachChunk(int32_t n, F&& f) {
  tbb::parallel_for(0, kChunks, [&](int c) {
    f(c, static_cast<int32_t>(int64_t(n) * c / kChunks), static_cast<int32_t>(int64_t(n) * (c + 1) / kChunks));
  });
}

template <class T>
Tree buildTreeOf(TreeType type, const LargeVector<int32_t>& neighbor, const VertexOrder& vo, const T* values,
                 const Dims& dims) {
  const int32_t n = static_cast<int32_t>(neighbor.size());
  Tree tree;
  tree.type = type;
  auto edgeEnds = [&](int32_t v, int32_t& lo, int32_t& hi) {
    const int32_t u = neighbor[v];
    if (u < 0) return false;
    lo = precedes(v, values[v], u, values[u]) ? v : u;
    hi = lo == v ? u : v;
    return true;
  };

  // Degrees of every vertex.
  LargeVector<uint8_t> down(n, 0), up(n, 0);
  tbb::parallel_for(int32_t(0), n, [&](int32_t v) {
    int32_t lo, hi;
    if (!edgeEnds(v, lo, hi)) return;
    std::atomic_ref<uint8_t>(up[lo]).fetch_add(1, std::memory_order_relaxed);
    std::atomic_ref<uint8_t>(down[hi]).fetch_add(1, std::memory_order_relaxed);
  });
  auto isNode = [&](int32_t v) { return !(down[v] == 1 && up[v] == 1); };

  // Nodes in vertex order. below[v] is a regular vertex's neighbour below, -(index + 1) for a node.
  LargeVector<int32_t> below(n), above(n);
  std::vector<int32_t> nodesBefore(kChunks + 1, 0);
  forEachChunk(n, [&](int c, int32_t begin, int32_t end) {
    for (int32_t i = begin; i < end; ++i) nodesBefore[c + 1] += isNode(vo.order[i]);
  });
  std::partial_sum(nodesBefore.begin(), nodesBefore.end(), nodesBefore.begin());
  tree.nodes.resize(nodesBefore.back());
  forEachChunk(n, [&](int c, int32_t begin, int32_t end) {
    int32_t k = nodesBefore[c];
    for (int32_t i = begin; i < end; ++i) {
      const int32_t v = vo.order[i];
      if (!isNode(v)) continue;
      below[v] = -k - 1;
      tree.nodes[k++] = {v, i, static_cast<double>(values[v]), classifyNode(down[v], up[v]), down[v], up[v]};
    }
  });
  auto nodeOf = [&](int32_t v) { return -below[v] - 1; };

  // A regular vertex has one edge below and one above: each is written once.
  tbb::parallel_for(int32_t(0), n, [&](int32_t v) {
    int32_t lo, hi;
    if (!edgeEnds(v, lo, hi)) return;
    if (!isNode(hi)) below[hi] = lo;
    if (!isNode(lo)) above[lo] = hi;
  });

  // Arcs start at the edges leaving a node upwards, in vertex-id order of the edge's owner.
  std::vector<std::vector<std::array<int32_t, 2>>> starts(kChunks);
  forEachChunk(n, [&](int c, int32_t begin, int32_t end) {
    for (int32_t v = begin; v < end; ++v) {
      int32_t lo, hi;
      if (edgeEnds(v, lo, hi) && isNode(lo)) starts[c].push_back({lo, hi});
    }
  });
  for (const auto& chunk : starts)
    for (const auto& [lo, hi] : chunk) tree.arcs.push_back({nodeOf(lo), -1, 0, {}});
  // Each arc climbs its chain of regular vertices to the node above; chains are disjoint.
  tree.vertexArc.resize(n);
  std::vector<int32_t> firstArc(kChunks + 1, 0);
  for (int c = 0; c < kChunks; ++c) firstArc[c + 1] = firstArc[c] + static_cast<int32_t>(starts[c].size());
  tbb::parallel_for(0, kChunks, [&](int c) {
    for (std::size_t k = 0; k < starts[c].size(); ++k) {
      const int32_t arc = firstArc[c] + static_cast<int32_t>(k);
      int32_t v = starts[c][k][1];
      int64_t regular = 0;
      for (; !isNode(v); v = above[v], ++regular) tree.vertexArc[v] = arc;
      tree.arcs[arc].upperNode = nodeOf(v);
      tree.arcs[arc].regularCount = regular;
    }
  });
  // Each node's own arc: its one arc below, else its arc above with the lowest upper node, else
  // its arc below with the lowest lower node (see Tree::vertexArc).
  std::vector<int32_t> nodeArc(tree.nodes.size(), -1);
  auto endOf = [&](int32_t arc, bool upper) { return upper ? tree.arcs[arc].upperNode : tree.arcs[arc].lowerNode; };
  auto offer = [&](int32_t node, int32_t arc, bool arcIsAbove) {
    const TreeNode& nd = tree.nodes[node];
    const bool wanted = nd.downDegree == 1 ? !arcIsAbove : (nd.upDegree > 0) == arcIsAbove;
    if (!wanted) return;
    int32_t& mine = nodeArc[node];
    if (mine < 0 || endOf(arc, arcIsAbove) < endOf(mine, arcIsAbove)) mine = arc;
  };
  for (int32_t a = 0; a < static_cast<int32_t>(tree.arcs.size()); ++a) {
    offer(tree.arcs[a].lowerNode, a, true);
    offer(tree.arcs[a].upperNode, a, false);
  }
  if (tree.arcs.empty()) {
    if (tree.nodes.size() != 1) throw std::logic_error("buildTree: a tree without arcs must have one node");
    tree.arcs.push_back({0, 0, 0, {}});
    nodeArc[0] = 0;
  }
  for (std::size_t k = 0; k < tree.nodes.size(); ++k) tree.vertexArc[tree.nodes[k].vertex] = nodeArc[k];

  // Number arcs by (lower node, upper node) so that ids do not depend on how the tree was built.
  std::vector<int32_t> byEnds(tree.arcs.size());
  std::iota(byEnds.begin(), byEnds.end(), 0);
  std::sort(byEnds.begin(), byEnds.end(), [&](int32_t a, int32_t b) {
    const TreeArc &x = tree.arcs[a], &y = tree.arcs[b];
    return x.lowerNode != y.lowerNode ? x.lowerNode < y.lowerNode : x.upperNode < y.upperNode;
  });
  std::vector<int32_t> newId(byEnds.size());
  std::vector<TreeArc> sorted(byEnds.size());
  for (std::size_t k = 0; k < byEnds.size(); ++k) {
    newId[byEnds[k]] = static_cast<int32_t>(k);
    sorted[k] = tree.arcs[byEnds[k]];
  }
  tree.arcs.swap(sorted);
  tbb::parallel_for(int32_t(0), n, [&](int32_t v) { tree.vertexArc[v] = newId[tree.vertexArc[v]]; });
  computeArcStats(tree, values, dims);
  return tree;
}

}  // namespace

Tree buildTree(TreeType type, const LargeVector<int32_t>& neighbor, const VertexOrder& order, const Volume& volume) {
  return visitValues(volume,
                     [&](const auto* values) { return buildTreeOf(type, neighbor, order, values, volume.dims); });
}

}  // namespace topovol
