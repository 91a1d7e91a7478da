// Join and split sweeps with union-find over the sorted vertices.
#include "topology/merge_tree.h"

#include <stdexcept>
#include <utility>

namespace topovol {

namespace {

// Union-find by rank over the swept vertices. A root's slot holds -(top + 1), where top is the
// component's most recently swept vertex: its current top in the augmented tree.
class ComponentForest {
 public:
  explicit ComponentForest(int32_t n) : up_(n), rank_(n) {}
  void start(int32_t v) {
    up_[v] = -(v + 1);
    rank_[v] = 0;
  }
  int32_t find(int32_t x) {
    while (up_[x] >= 0) {
      const int32_t next = up_[x];
      if (up_[next] >= 0) up_[x] = up_[next];  // path halving
      x = next;
    }
    return x;
  }
  int32_t top(int32_t root) const { return -up_[root] - 1; }
  void setTop(int32_t root, int32_t v) { up_[root] = -(v + 1); }
  // Joins two roots; returns the new root (its top is to be set by the caller).
  int32_t unite(int32_t a, int32_t b) {
    if (rank_[a] < rank_[b]) std::swap(a, b);
    if (rank_[a] == rank_[b]) ++rank_[a];
    up_[b] = a;
    return a;
  }

 private:
  LargeVector<int32_t> up_;
  LargeVector<uint8_t> rank_;
};

template <bool Upwards, class T>
AugmentedMergeTree sweep(const Volume& volume, const T* values, const VertexOrder& vo) {
  const GridMesh mesh(volume.dims);
  const int32_t n = mesh.vertexCount();
  AugmentedMergeTree t;
  t.parent.resize(n);
  t.childXor.assign(n, 0);
  t.childCount.assign(n, 0);
  ComponentForest components(n);
  // The oldest leaf of each component (elder rule) waits in the parent slot of the component's
  // top, which stays unused until the top gets its parent: -(leaf + 2) there.
  auto elderOf = [&](int32_t top) { return -t.parent[top] - 2; };
  // Earlier in the sweep.
  auto before = [values](int32_t a, int32_t b) {
    return Upwards ? precedes(a, values[a], b, values[b]) : precedes(b, values[b], a, values[a]);
  };

  for (int32_t step = 0; step < n; ++step) {
    const int32_t v = vo.order[Upwards ? step : n - 1 - step];
    const T value = values[v];
    int32_t root = v, oldest = -1, count = 0;
    int32_t elders[14];
    components.start(v);
    mesh.forEachNeighbor(v, [&](int32_t u) {
      if (Upwards ? !precedes(u, values[u], v, value) : !precedes(v, value, u, values[u])) return;  // not swept yet
      const int32_t other = components.find(u);
      if (other == root) return;  // already joined through another neighbour
      const int32_t top = components.top(other);
      const int32_t leaf = elderOf(top);
      elders[count++] = leaf;
      if (oldest < 0 || before(leaf, oldest)) oldest = leaf;
      t.parent[top] = v;
      t.childXor[v] ^= top;
      root = components.unite(root, other);
    });
    components.setTop(root, v);
    t.childCount[v] = static_cast<uint8_t>(count);
    t.parent[v] = -((count == 0 ? v : oldest) + 2);
    // Every younger branch dies at this saddle.
    for (int i = 0; i < count && count > 1; ++i) {
      if (elders[i] == oldest) continue;
      PersistencePair p;
      p.type = Upwards ? PairType::MinSaddle : PairType::SaddleMax;
      p.birthVertex = Upwards ? elders[i] : v;
      p.deathVertex = Upwards ? v : elders[i];
      p.birthValue = volume.valueAt(p.birthVertex);
      p.deathValue = volume.valueAt(p.deathVertex);
      t.pairs.push_back(p);
    }
  }
  t.root = vo.order[Upwards ? n - 1 : 0];
  t.parent[t.root] = -1;
  return t;
}

}  // namespace

AugmentedMergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction) {
  switch (direction) {
    case TreeType::Join:
      return visitValues(volume, [&](const auto* values) { return sweep<true>(volume, values, order); });
    case TreeType::Split:
      return visitValues(volume, [&](const auto* values) { return sweep<false>(volume, values, order); });
    case TreeType::Contour: break;
  }
  throw std::logic_error("sweepMergeTree: the direction must be Join or Split");
}

}  // namespace topovol
