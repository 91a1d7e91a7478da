// Join and split sweeps with union-find over the sorted vertices.
#include "topology/merge_tree.h"

#include "topology/grid_mesh.h"
#include "topology/interpolant_mesh.h"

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

// TTK's triangulation of the grid: vertices compare by value, ties by id.
template <class T> class FreudenthalGraph {
 public:
  FreudenthalGraph(const Volume& volume, const T* values) : mesh_(volume.dims), values_(values) {}
  int32_t elementCount() const { return mesh_.vertexCount(); }
  bool precedes(int32_t a, int32_t b) const { return topovol::precedes(a, values_[a], b, values_[b]); }
  double value(int32_t v) const { return static_cast<double>(values_[v]); }
  template <bool Upwards, class F> void forEachSwept(int32_t v, F&& f) const {
    const T value = values_[v];
    mesh_.forEachNeighbor(v, [&](int32_t u) {
      if (Upwards ? topovol::precedes(u, values_[u], v, value) : topovol::precedes(v, value, u, values_[u])) f(u);
    });
  }

 private:
  GridMesh mesh_;
  const T* values_;
};

// The sweep over any graph with elementCount(), precedes(a, b), value(v) and forEachSwept<Upwards>(v, f)
// (neighbours already swept, at most 14).
template <bool Upwards, class Graph> MergeTree sweep(const Graph& graph, const VertexOrder& vo, Progress& progress) {
  const int32_t n = graph.elementCount();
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
  auto before = [&graph](int32_t a, int32_t b) { return Upwards ? graph.precedes(a, b) : graph.precedes(b, a); };

  constexpr int32_t kReportEvery = 1 << 16;
  for (int32_t step = 0; step < n; ++step) {
    if (step % kReportEvery == kReportEvery - 1) progress.advance(kReportEvery);
    const int32_t v = vo.order[Upwards ? step : n - 1 - step];
    int32_t root = v, oldest = -1, count = 0;
    int32_t arcsIn[14];
    components.start(v);
    graph.template forEachSwept<Upwards>(v, [&](int32_t u) {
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
      p.birthValue = graph.value(p.birthVertex);
      p.deathValue = graph.value(p.deathVertex);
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
  progress.advance(n % kReportEvery);
  return t;
}

template <class Graph>
MergeTree sweepIn(TreeType direction, const Graph& graph, const VertexOrder& order, Progress& progress) {
  if (direction == TreeType::Contour) throw std::logic_error("sweepMergeTree: the direction must be Join or Split");
  return direction == TreeType::Join ? sweep<true>(graph, order, progress) : sweep<false>(graph, order, progress);
}

}  // namespace

MergeTree sweepMergeTree(const Volume& volume, const VertexOrder& order, TreeType direction, Progress& progress) {
  return visitValues(volume, [&](const auto* values) {
    return sweepIn(direction, FreudenthalGraph(volume, values), order, progress);
  });
}

MergeTree sweepMergeTree(const InterpolantMesh& mesh, TreeType direction, Progress& progress) {
  return sweepIn(direction, mesh, mesh.order(), progress);
}

}  // namespace topovol
