// From an augmented tree (an edge per vertex) to nodes, arcs and each vertex's arc.
#include "topology/tree.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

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

// Per-arc voxel statistics in one pass over the vertices.
void computeArcStats(Tree& tree, const Volume& volume) {
  const auto& d = volume.dims;
  visitValues(volume, [&](const auto* values) {
    int64_t v = 0;
    for (int32_t z = 0; z < d[2]; ++z)
      for (int32_t y = 0; y < d[1]; ++y)
        for (int32_t x = 0; x < d[0]; ++x, ++v) {
          RegionStats& s = tree.arcs[tree.vertexArc[v]].stats;
          const double value = static_cast<double>(values[v]);
          if (s.voxelCount++ == 0) {
            s.valueMin = s.valueMax = value;
            s.bboxMin = s.bboxMax = {x, y, z};
            continue;
          }
          s.valueMin = std::min(s.valueMin, value);
          s.valueMax = std::max(s.valueMax, value);
          const std::array<int32_t, 3> p{x, y, z};
          for (int a = 0; a < 3; ++a) {
            s.bboxMin[a] = std::min(s.bboxMin[a], p[a]);
            s.bboxMax[a] = std::max(s.bboxMax[a], p[a]);
          }
        }
  });
}

}  // namespace

Tree buildTree(TreeType type, const LargeVector<int32_t>& neighbor, const VertexOrder& vo, const Volume& volume) {
  const int32_t n = static_cast<int32_t>(neighbor.size());
  const int32_t* rank = vo.rank.data();
  Tree tree;
  tree.type = type;

  // Degrees of every vertex.
  LargeVector<uint8_t> down(n, 0), up(n, 0);
  for (int32_t v = 0; v < n; ++v) {
    const int32_t u = neighbor[v];
    if (u < 0) continue;
    const bool vLower = rank[v] < rank[u];
    ++up[vLower ? v : u];
    ++down[vLower ? u : v];
  }
  auto isNode = [&](int32_t v) { return !(down[v] == 1 && up[v] == 1); };

  // link[v]: for a regular vertex its neighbour below; for a node -(node index + 1).
  LargeVector<int32_t> link(n, 0);
  for (int32_t i = 0; i < n; ++i) {
    const int32_t v = vo.order[i];
    if (!isNode(v)) continue;
    link[v] = -static_cast<int32_t>(tree.nodes.size()) - 1;
    tree.nodes.push_back({v, i, volume.valueAt(v), classifyNode(down[v], up[v]), down[v], up[v]});
  }
  auto nodeOf = [&](int32_t v) { return -link[v] - 1; };
  for (int32_t v = 0; v < n; ++v) {
    const int32_t u = neighbor[v];
    if (u < 0) continue;
    const int32_t lo = rank[v] < rank[u] ? v : u, hi = lo == v ? u : v;
    if (!isNode(hi)) link[hi] = lo;
  }

  // Regular vertices take the arc of their neighbour below, in rising order; an arc starts above a node.
  tree.vertexArc.assign(n, -1);
  for (int32_t i = 0; i < n; ++i) {
    const int32_t v = vo.order[i];
    if (isNode(v)) continue;
    const int32_t lo = link[v];
    if (isNode(lo)) {
      tree.vertexArc[v] = static_cast<int32_t>(tree.arcs.size());
      tree.arcs.push_back({nodeOf(lo), -1, 0, {}});
    } else {
      tree.vertexArc[v] = tree.vertexArc[lo];
    }
    ++tree.arcs[tree.vertexArc[v]].regularCount;
  }
  // Close arcs at their upper node; an edge between two nodes is an arc of its own.
  for (int32_t v = 0; v < n; ++v) {
    const int32_t u = neighbor[v];
    if (u < 0) continue;
    const int32_t lo = rank[v] < rank[u] ? v : u, hi = lo == v ? u : v;
    if (!isNode(hi)) continue;
    if (isNode(lo))
      tree.arcs.push_back({nodeOf(lo), nodeOf(hi), 0, {}});
    else
      tree.arcs[tree.vertexArc[lo]].upperNode = nodeOf(hi);
  }
  // Each node's own arc: its one arc below, else its arc above with the lowest upper node, else
  // its arc below with the lowest lower node (see Tree::vertexArc).
  std::vector<int32_t> nodeArc(tree.nodes.size(), -1);
  auto rankOf = [&](int32_t arc, bool byUpper) {
    return byUpper ? tree.arcs[arc].upperNode : tree.arcs[arc].lowerNode;
  };
  auto offer = [&](int32_t node, int32_t arc, bool arcIsAbove) {
    const TreeNode& nd = tree.nodes[node];
    const bool wanted = nd.downDegree == 1 ? !arcIsAbove : (nd.upDegree > 0) == arcIsAbove;
    if (!wanted) return;
    int32_t& mine = nodeArc[node];
    if (mine < 0 || rankOf(arc, arcIsAbove) < rankOf(mine, arcIsAbove)) mine = arc;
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
  computeArcStats(tree, volume);
  return tree;
}

}  // namespace topovol
