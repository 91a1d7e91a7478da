// Join and split sweeps with union-find over the sorted vertices.
#include "topology/merge_tree.h"

#include "topology/grid_mesh.h"

#include <algorithm>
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
MergeTree sweep(const Volume& volume, const T* values, const VertexOrder& vo) {
  const GridMesh mesh(volume.dims);
  const int32_t n = mesh.vertexCount();
  MergeTree t;
  t.vertexArc.resize(n);
  // Arcs as (start, end) in sweep order while sweeping; each with the oldest leaf below it.
  std::vector<std::array<int32_t, 2>>& arcs = t.arcs;
  std::vector<int32_t> arcElder;
  auto startArc = [&](int32_t v, int32_t elder) {
    arcs.push_back({v, -1});
    arcElder.push_back(elder);
    return static_cast<int32_t>(arcs.size()) - 1;
  };
  ComponentForest components(n);
  // Earlier in the sweep.
  auto before = [values](int32_t a, int32_t b) {
    return Upwards ? precedes(a, values[a], b, values[b]) : precedes(b, values[b], a, values[a]);
  };

  for (int32_t step = 0; step < n; ++step) {
    const int32_t v = vo.order[Upwards ? step : n - 1 - step];
    const T value = values[v];
    int32_t root = v, oldest = -1, count = 0;
    int32_t arcsIn[14];
    components.start(v);
    mesh.forEachNeighbor(v, [&](int32_t u) {
      if (Upwards ? !precedes(u, values[u], v, value) : !precedes(v, value, u, values[u])) return;  // not swept yet
      const int32_t other = components.find(u);
      if (other == root) return;  // already joined through another neighbour
      // A component's current arc is the arc of its most recently swept vertex.
      const int32_t arc = t.vertexArc[components.top(other)];
      arcsIn[count++] = arc;
      if (oldest < 0 || before(arcElder[arc], oldest)) oldest = arcElder[arc];
      root = components.unite(root, other);
    });
    components.setTop(root, v);
    if (count == 1) {
      t.vertexArc[v] = arcsIn[0];
      continue;
    }
    // A leaf starts an arc; at a saddle the arcs below end, every younger branch dies, and one
    // arc starts (unless the saddle is the last vertex, the root).
    for (int i = 0; i < count; ++i) {
      arcs[arcsIn[i]][1] = v;
      const int32_t leaf = arcElder[arcsIn[i]];
      if (leaf == oldest) continue;
      PersistencePair p;
      p.type = Upwards ? PairType::MinSaddle : PairType::SaddleMax;
      p.birthVertex = Upwards ? leaf : v;
      p.deathVertex = Upwards ? v : leaf;
      p.birthValue = static_cast<double>(values[p.birthVertex]);
      p.deathValue = static_cast<double>(values[p.deathVertex]);
      t.pairs.push_back(p);
    }
    const bool isRoot = step == n - 1;
    if (!isRoot || count == 0)
      t.vertexArc[v] = startArc(v, count == 0 ? v : oldest);
    else  // a root saddle belongs to its arc below with the lowest lower node: the oldest start
      t.vertexArc[v] = *std::min_element(arcsIn, arcsIn + count, [&](int32_t a, int32_t b) {
        return Upwards ? before(arcs[a][0], arcs[b][0]) : before(arcs[b][0], arcs[a][0]);
      });
  }
  // A regular root closes the one open arc, its own; a one-vertex volume has no arc.
  const int32_t root = vo.order[Upwards ? n - 1 : 0];
  if (n == 1)
    arcs.clear();
  else if (arcs[t.vertexArc[root]][1] < 0)
    arcs[t.vertexArc[root]][1] = root;
  if (!Upwards)
    for (auto& a : arcs) std::swap(a[0], a[1]);
  return t;
}

}  // namespace

MergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction) {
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
