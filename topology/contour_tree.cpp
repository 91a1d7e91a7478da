// Node-level leaf peeling of join and split trees, and the augmentation by claims.
#include "topology/contour_tree.h"

#include "topology/interpolant_mesh.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <climits>
#include <numeric>
#include <span>
#include <stdexcept>

#include <tbb/parallel_for.h>

namespace topovol {

namespace {

// A tree over the nodes (compact ids in vertex order): each node's parent, its number of
// children, and the xor of their ids (which names the child when one is left).
struct NodeTree {
  std::vector<int32_t> parent, childXor;
  std::vector<uint8_t> childCount;
  explicit NodeTree(std::size_t m) : parent(m, -1), childXor(m, 0), childCount(m, 0) {}
  void link(int32_t child, int32_t to) {
    parent[child] = to;
    childXor[to] ^= child;
    ++childCount[to];
  }
};

// Removes leaf v (no child in `from`) and splices v (one child) out of `other`; returns v's
// parent in `from`, the other end of v's contour-tree arc.
int32_t peel(int32_t v, NodeTree& from, NodeTree& other) {
  const int32_t p = from.parent[v];
  --from.childCount[p];
  from.childXor[p] ^= v;
  const int32_t child = other.childXor[v];
  const int32_t grand = other.parent[v];
  other.parent[child] = grand;
  if (grand >= 0) other.childXor[grand] ^= v ^ child;
  return p;
}

// The nodes among the vertices: a bitmap with each word's count of nodes before it, and the
// compact ids by rank in id order. A node's compact id in O(1) for 1/8 + 1/16 byte a vertex and 4
// bytes a node, where an id array over the vertices took 4 bytes a vertex.
class NodeIndex {
 public:
  NodeIndex() = default;
  NodeIndex(int64_t elements, const std::vector<int32_t>& nodesInOrder) {
    const int64_t words = (elements + 63) / 64;
    bits_.assign(words, 0);
    for (int32_t v : nodesInOrder) bits_[v >> 6] |= uint64_t(1) << (v & 63);
    before_.resize(words);
    int32_t count = 0;
    for (int64_t w = 0; w < words; ++w) {
      before_[w] = count;
      count += std::popcount(bits_[w]);
    }
    byRank_.resize(nodesInOrder.size());
    for (int32_t k = 0; k < static_cast<int32_t>(nodesInOrder.size()); ++k) byRank_[rank(nodesInOrder[k])] = k;
  }
  bool has(int32_t v) const { return bits_[v >> 6] >> (v & 63) & 1; }
  int32_t compact(int32_t node) const { return byRank_[rank(node)]; }

 private:
  int32_t rank(int32_t v) const {
    return before_[v >> 6] + std::popcount(bits_[v >> 6] & ((uint64_t(1) << (v & 63)) - 1));
  }
  std::vector<uint64_t> bits_;
  std::vector<int32_t> before_, byRank_;
};

template <class T> class Merger {
 public:
  Merger(MergeTree&& join, MergeTree&& split, const std::vector<std::pair<int32_t, int32_t>>& nodes, const T* values)
      : join_(std::move(join)), split_(std::move(split)), values_(values), placed_(nodes) {
    nodes_.reserve(nodes.size());
    for (const auto& [position, v] : nodes) nodes_.push_back(v);
    nodeIndex_ = NodeIndex(static_cast<int64_t>(join_.vertexArc.size()), nodes_);
  }

  ContourTreeArcs run() {
    ContourTreeArcs out;
    if (nodes_.size() <= 1) {  // one vertex
      out.vertexArc = std::move(join_.vertexArc);
      return out;
    }
    buildNodeTrees();
    peelLeaves(out);
    assignRegularVertices(out);
    assignNodes(out);
    keepArcEnds(out);
    return out;
  }

 private:
  // Both trees over all nodes, each arc cut at the other tree's nodes on it.
  void buildNodeTrees() {
    const auto m = nodes_.size();
    std::vector<uint8_t> inJoin(m, 0), inSplit(m, 0);
    for (const auto& [lo, hi] : join_.arcs) inJoin[compact(lo)] = inJoin[compact(hi)] = 1;
    for (const auto& [lo, hi] : split_.arcs) inSplit[compact(lo)] = inSplit[compact(hi)] = 1;
    onJoinArc_ = cutLists(join_, inJoin);
    onSplitArc_ = cutLists(split_, inSplit);
    J_ = NodeTree(m);
    S_ = NodeTree(m);
    for (std::size_t a = 0; a < join_.arcs.size(); ++a) {
      int32_t below = compact(join_.arcs[a][0]);
      for (const Cut& c : onJoinArc_.of(a)) J_.link(std::exchange(below, c.node), c.node);
      J_.link(below, compact(join_.arcs[a][1]));
    }
    for (std::size_t a = 0; a < split_.arcs.size(); ++a) {
      int32_t above = compact(split_.arcs[a][1]);
      const auto cuts = onSplitArc_.of(a);
      for (auto it = cuts.rbegin(); it != cuts.rend(); ++it) S_.link(std::exchange(above, it->node), it->node);
      S_.link(above, compact(split_.arcs[a][0]));
    }
  }

  // Peels leaves; each peeled arc claims the sub-arcs it runs along in its tree as it was before
  // peeling (a sub-arc is named by the node at its start: below in the join tree, above in the
  // split tree), unless an earlier arc claimed them.
  void peelLeaves(ContourTreeArcs& out) {
    const auto m = static_cast<int32_t>(nodes_.size());
    const std::vector<int32_t> joinUp = J_.parent, splitDown = S_.parent;
    claimJoin_.assign(m, INT_MAX);
    claimSplit_.assign(m, INT_MAX);
    auto isLower = [&](int32_t v) { return J_.childCount[v] == 0 && S_.childCount[v] == 1; };
    auto isUpper = [&](int32_t v) { return S_.childCount[v] == 0 && J_.childCount[v] == 1; };
    std::vector<int32_t> leaves;
    for (int32_t k = 0; k < m; ++k)
      if (isLower(k) || isUpper(k)) leaves.push_back(k);
    std::vector<uint8_t> removed(m, 0);
    while (static_cast<int32_t>(out.arcs.size()) < m - 1) {
      if (leaves.empty()) throw std::logic_error("mergeContourTree: join and split trees are inconsistent");
      const int32_t v = leaves.back();
      leaves.pop_back();
      if (removed[v]) continue;
      const bool lower = isLower(v);
      if (!lower && !isUpper(v)) continue;
      const int32_t p = lower ? peel(v, J_, S_) : peel(v, S_, J_);
      const auto arc = static_cast<int32_t>(out.arcs.size());
      const std::vector<int32_t>& path = lower ? joinUp : splitDown;
      std::vector<int32_t>& claims = lower ? claimJoin_ : claimSplit_;
      for (int32_t x = v; x != p; x = path[x])
        if (claims[x] == INT_MAX) claims[x] = arc;
      out.arcs.push_back({nodes_[std::min(v, p)], nodes_[std::max(v, p)]});
      removed[v] = 1;
      if (isLower(p) || isUpper(p)) leaves.push_back(p);
    }
  }

  // Every regular vertex takes the first claim of the join and split sub-arcs it lies on.
  void assignRegularVertices(ContourTreeArcs& out) {
    out.vertexArc = std::move(join_.vertexArc);  // read as the join arcs, written as the result
    LargeVector<int32_t>& vertexArc = out.vertexArc;
    const LargeVector<int32_t>& splitArc = split_.vertexArc;
    std::vector<int32_t> joinArcStart(join_.arcs.size()), splitArcStart(split_.arcs.size());
    for (std::size_t a = 0; a < join_.arcs.size(); ++a) joinArcStart[a] = compact(join_.arcs[a][0]);
    for (std::size_t a = 0; a < split_.arcs.size(); ++a) splitArcStart[a] = compact(split_.arcs[a][1]);
    std::atomic<bool> consistent = true;
    tbb::parallel_for(int32_t(0), static_cast<int32_t>(vertexArc.size()), [&](int32_t w) {
      if (nodeIndex_.has(w)) return;
      const auto joinCuts = onJoinArc_.of(vertexArc[w]);
      const auto splitCuts = onSplitArc_.of(splitArc[w]);
      // The cut just below w on its join arc, and just above it on its split arc.
      const T value = values_[w];
      auto firstAbove = [&](std::span<const Cut> cuts) {
        return std::upper_bound(cuts.begin(), cuts.end(), w,
                                [&](int32_t x, const Cut& c) { return precedes(x, value, c.vertex, c.value); });
      };
      const auto j = firstAbove(joinCuts), s = firstAbove(splitCuts);
      const int32_t joinSub = j == joinCuts.begin() ? joinArcStart[vertexArc[w]] : (j - 1)->node;
      const int32_t splitSub = s == splitCuts.end() ? splitArcStart[splitArc[w]] : s->node;
      const int32_t arc = std::min(claimJoin_[joinSub], claimSplit_[splitSub]);
      if (arc == INT_MAX) consistent = false;
      vertexArc[w] = arc;
    });
    if (!consistent) throw std::logic_error("mergeContourTree: a vertex lies on no claimed sub-arc");
  }

  // The other tree's nodes on each arc of a tree, in vertex order, with their values at hand for
  // searching; all arcs' lists in one array.
  struct Cut {
    T value;
    int32_t vertex, node;
  };
  struct CutLists {
    std::vector<int32_t> begin;  // per arc, and one past the last
    std::vector<Cut> cuts;
    std::span<const Cut> of(int32_t arc) const {
      return {cuts.data() + begin[arc], static_cast<std::size_t>(begin[arc + 1] - begin[arc])};
    }
  };
  CutLists cutLists(const MergeTree& tree, const std::vector<uint8_t>& isTreeNode) const {
    CutLists lists;
    lists.begin.assign(tree.arcs.size() + 1, 0);
    for (std::size_t k = 0; k < nodes_.size(); ++k)
      if (!isTreeNode[k]) ++lists.begin[tree.vertexArc[nodes_[k]] + 1];
    std::partial_sum(lists.begin.begin(), lists.begin.end(), lists.begin.begin());
    lists.cuts.resize(lists.begin.back());
    std::vector<int32_t> next(lists.begin.begin(), lists.begin.end() - 1);
    for (int32_t k = 0; k < static_cast<int32_t>(nodes_.size()); ++k)
      if (!isTreeNode[k]) lists.cuts[next[tree.vertexArc[nodes_[k]]]++] = {values_[nodes_[k]], nodes_[k], k};
    return lists;
  }

  int32_t compact(int32_t vertex) const { return nodeIndex_.compact(vertex); }

  // A node's arc: its one arc below, else its arc above with the lowest upper node, else its arc
  // below with the lowest lower node (Tree::vertexArc).
  void assignNodes(ContourTreeArcs& out) const {
    const auto m = nodes_.size();
    std::vector<int32_t> down(m, 0), up(m, 0), chosen(m, -1);
    for (const auto& [lo, hi] : out.arcs) {
      ++up[compact(lo)];
      ++down[compact(hi)];
    }
    auto offer = [&](int32_t node, int32_t arc, bool arcIsAbove) {
      const bool wanted = down[node] == 1 ? !arcIsAbove : (up[node] > 0) == arcIsAbove;
      if (!wanted) return;
      const int32_t other = arcIsAbove ? 1 : 0;  // the arc's far end decides
      if (chosen[node] < 0 || precedes(out.arcs[arc][other], values_[out.arcs[arc][other]],
                                       out.arcs[chosen[node]][other], values_[out.arcs[chosen[node]][other]]))
        chosen[node] = arc;
    };
    for (int32_t a = 0; a < static_cast<int32_t>(out.arcs.size()); ++a) {
      offer(compact(out.arcs[a][0]), a, true);
      offer(compact(out.arcs[a][1]), a, false);
    }
    for (std::size_t k = 0; k < m; ++k) out.vertexArc[nodes_[k]] = chosen[k];
  }

  // The nodes that end a contour-tree arc, with their places in the order.
  void keepArcEnds(ContourTreeArcs& out) const {
    std::vector<uint8_t> isEnd(nodes_.size(), 0);
    for (const auto& [lo, hi] : out.arcs) isEnd[compact(lo)] = isEnd[compact(hi)] = 1;
    for (std::size_t k = 0; k < nodes_.size(); ++k)
      if (isEnd[k]) out.nodes.push_back(placed_[k]);
  }

  MergeTree join_, split_;
  const T* values_;
  const std::vector<std::pair<int32_t, int32_t>>& placed_;  // (place in the order, vertex) by compact id
  std::vector<int32_t> nodes_;  // node vertices in vertex order; index = compact id
  NodeIndex nodeIndex_;
  NodeTree J_{0}, S_{0};  // join and split trees over the nodes
  CutLists onJoinArc_, onSplitArc_;
  std::vector<int32_t> claimJoin_, claimSplit_;  // the first arc to claim each sub-arc
};

}  // namespace

ContourTreeArcs mergeContourTree(MergeTree&& join, MergeTree&& split,
                                 const std::vector<std::pair<int32_t, int32_t>>& nodes, const Volume& volume) {
  return visitValues(volume, [&](const auto* values) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(values)>>;
    return Merger<T>(std::move(join), std::move(split), nodes, values).run();
  });
}

// Ranks are distinct, so comparing them as values orders the elements as the mesh does.
ContourTreeArcs mergeContourTree(MergeTree&& join, MergeTree&& split, const InterpolantMesh& mesh) {
  const auto nodes = nodesInOrder({&join.arcs, &split.arcs}, mesh.order());
  return Merger<int32_t>(std::move(join), std::move(split), nodes, mesh.ranks().data()).run();
}

}  // namespace topovol
