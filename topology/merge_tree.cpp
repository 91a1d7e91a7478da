// Join and split sweeps with union-find over the sorted vertices.
#include "topology/merge_tree.h"

#include <stdexcept>

namespace topovol {

namespace {

// Union-find whose representative is always the component's most recently swept vertex, so the
// representative is also the component's current top in the augmented tree.
class TopFinder {
 public:
  explicit TopFinder(int32_t n) : up_(n) {}
  void start(int32_t v) { up_[v] = v; }
  void attach(int32_t top, int32_t v) { up_[top] = v; }
  int32_t find(int32_t x) {
    while (up_[x] != x) {
      up_[x] = up_[up_[x]];
      x = up_[x];
    }
    return x;
  }

 private:
  std::vector<int32_t> up_;
};

template <bool Upwards>
AugmentedMergeTree sweep(const Volume& volume, const VertexOrder& vo) {
  const GridMesh mesh(volume.dims);
  const int32_t n = mesh.vertexCount();
  const int32_t* rank = vo.rank.data();
  AugmentedMergeTree t;
  t.parent.assign(n, -1);
  t.childXor.assign(n, 0);
  t.childCount.assign(n, 0);
  TopFinder components(n);
  // The oldest leaf of each component, kept at its representative (elder rule).
  std::vector<int32_t> elder(n, -1);
  auto older = [rank](int32_t a, int32_t b) { return Upwards ? rank[a] < rank[b] : rank[a] > rank[b]; };

  for (int32_t step = 0; step < n; ++step) {
    const int32_t v = vo.order[Upwards ? step : n - 1 - step];
    const int32_t rv = rank[v];
    int32_t oldest = -1;
    int32_t tops[14];
    int count = 0;
    components.start(v);
    mesh.forEachNeighbor(v, [&](int32_t u) {
      if (Upwards ? rank[u] >= rv : rank[u] <= rv) return;  // not swept yet
      const int32_t top = components.find(u);
      if (top == v) return;  // already joined through another neighbour
      components.attach(top, v);
      t.parent[top] = v;
      t.childXor[v] ^= top;
      tops[count++] = top;
      if (oldest < 0 || older(elder[top], oldest)) oldest = elder[top];
    });
    t.childCount[v] = static_cast<uint8_t>(count);
    elder[v] = count == 0 ? v : oldest;
    // Every younger branch dies at this saddle.
    for (int i = 0; i < count && count > 1; ++i) {
      const int32_t leaf = elder[tops[i]];
      if (leaf == oldest) continue;
      PersistencePair p;
      p.type = Upwards ? PairType::MinSaddle : PairType::SaddleMax;
      p.birthVertex = Upwards ? leaf : v;
      p.deathVertex = Upwards ? v : leaf;
      p.birthValue = volume.valueAt(p.birthVertex);
      p.deathValue = volume.valueAt(p.deathVertex);
      t.pairs.push_back(p);
    }
  }
  t.root = vo.order[Upwards ? n - 1 : 0];
  t.elder = elder[t.root];
  return t;
}

}  // namespace

AugmentedMergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction) {
  switch (direction) {
    case TreeType::Join: return sweep<true>(volume, order);
    case TreeType::Split: return sweep<false>(volume, order);
    case TreeType::Contour: break;
  }
  throw std::logic_error("sweepMergeTree: the direction must be Join or Split");
}

}  // namespace topovol
