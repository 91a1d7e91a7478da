// Leaf-peeling merge of join and split trees.
#include "topology/contour_tree.h"

#include <stdexcept>

namespace topovol {

namespace {

// One side of the merge: the tree whose parent is the contour-tree arc of a leaf removed from it,
// and the other tree, in which the removed vertex is spliced out of a chain.
struct TreeView {
  int32_t* parent;
  int32_t* childXor;
  uint8_t* childCount;
};

// Removes leaf v (no child here) from `from`, and splices v (one child) out of `other`.
// Returns v's parent in `from`: the other end of v's contour-tree arc.
int32_t peel(int32_t v, TreeView from, TreeView other) {
  const int32_t p = from.parent[v];
  --from.childCount[p];
  from.childXor[p] ^= v;
  const int32_t child = other.childXor[v];
  const int32_t grand = other.parent[v];
  other.parent[child] = grand;
  if (grand >= 0) other.childXor[grand] ^= v ^ child;
  return p;
}

}  // namespace

LargeVector<int32_t> mergeContourTree(AugmentedMergeTree&& join, AugmentedMergeTree&& split) {
  const int32_t n = static_cast<int32_t>(join.parent.size());
  const TreeView J{join.parent.data(), join.childXor.data(), join.childCount.data()};
  const TreeView S{split.parent.data(), split.childXor.data(), split.childCount.data()};
  // A removed vertex's join-tree child xor is never read again: it holds the vertex's arc end.
  LargeVector<int32_t> neighbor = std::move(join.childXor);
  auto isLower = [&](int32_t v) { return J.childCount[v] == 0 && S.childCount[v] == 1; };
  auto isUpper = [&](int32_t v) { return S.childCount[v] == 0 && J.childCount[v] == 1; };

  std::vector<int32_t> leaves;
  for (int32_t v = 0; v < n; ++v)
    if (isLower(v) || isUpper(v)) leaves.push_back(v);
  // A removed vertex is marked by a join-tree child count no vertex has.
  constexpr uint8_t kRemoved = 0xff;
  auto removed = [&](int32_t v) { return J.childCount[v] == kRemoved; };
  int32_t removedCount = 0;
  while (removedCount < n - 1) {
    if (leaves.empty()) throw std::logic_error("mergeContourTree: join and split trees are inconsistent");
    const int32_t v = leaves.back();
    leaves.pop_back();
    if (removed(v)) continue;
    int32_t p;
    if (isLower(v))
      p = peel(v, J, S);
    else if (isUpper(v))
      p = peel(v, S, J);
    else
      continue;
    neighbor[v] = p;
    J.childCount[v] = kRemoved;
    ++removedCount;
    if (isLower(p) || isUpper(p)) leaves.push_back(p);
  }
  for (int32_t v = 0; v < n; ++v)
    if (!removed(v)) neighbor[v] = -1;
  return neighbor;
}

}  // namespace topovol
