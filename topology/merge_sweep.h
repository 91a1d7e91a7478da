// The union-find sweep that makes a merge tree (libtourtre's ct_sweep), over any graph: the whole
// grid, one slab of it, or the slabs' reduced graph (merge_tree_slabs.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "topology/base/base.h"
#include "topology/grid_mesh.h"
#include "topology/merge_tree.h"
#include "topology/tree_types.h"
#include "topology/vertex_order.h"

namespace topovol::sweep {

// Union-find over a sweep's arcs: a component of the swept elements is the set of arcs swept in
// it. An element's component is found from its own arc, so the sweep needs no per-element forest
// (4 bytes an element less), and the forest it walks is the arcs', far smaller than the grid and
// mostly in cache. Roots link by a fixed pseudo-random priority (randomized linking by index:
// Goel, Khanna, Larkin and Tarjan 2014), which needs no rank; a root's slot holds -(open + 1),
// where open is its component's open arc.
class ArcForest {
 public:
  int32_t add() {  // a new arc, open, alone in its component
    const auto arc = static_cast<int32_t>(up_.size());
    up_.push_back(-(arc + 1));
    return arc;
  }
  int32_t find(int32_t x) {
    while (up_[x] >= 0) {
      const int32_t next = up_[x];
      if (up_[next] >= 0) up_[x] = up_[next];  // path splitting
      x = next;
    }
    return x;
  }
  int32_t openArc(int32_t root) const { return -up_[root] - 1; }
  // Joins the components of `arcs` (their open arcs) with that of the new arc `open`.
  void join(const int32_t* arcs, int count, int32_t open) {
    int32_t root = open;
    for (int i = 0; i < count; ++i) {
      int32_t other = find(arcs[i]);
      if (priority(root) < priority(other)) std::swap(root, other);
      up_[other] = root;
    }
    up_[root] = -(open + 1);
  }

 private:
  static uint64_t priority(int32_t x) { return mixBits(uint64_t(x)); }  // bijective: no ties
  std::vector<int32_t> up_;
};

// TTK's triangulation of a grid (or of a slab of one, given its first value): vertices compare
// by value, ties by id.
template <class T> class FreudenthalGraph {
 public:
  FreudenthalGraph(const Dims& dims, const T* values) : mesh_(dims), values_(values) {}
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

// A merge tree as swept: arcs as {first, last} element in sweep order, and the elder rule's pairs.
struct SweptTree {
  std::vector<std::array<int32_t, 2>> arcs;
  std::vector<PersistencePair> pairs;
};

// Sweeps `graph` (elementCount(), precedes(a, b), value(v), forEachSwept<Upwards>(v, f) calling f
// for the neighbours already swept) in the order forEachInOrder(f) visits its elements, writing
// each element's arc to arcOf[element] (Tree::vertexArc's rule, in sweep order: a leaf's or
// saddle's arc is the arc after it, the root's the arc before it). Advances `progress` by one a
// visited element.
template <bool Upwards, class Graph, class ForEach>
SweptTree sweepGraph(const Graph& graph, ForEach&& forEachInOrder, int32_t* arcOf, Progress& progress) {
  const int32_t n = graph.elementCount();
  SweptTree t;
  std::vector<std::array<int32_t, 2>>& arcs = t.arcs;
  std::vector<int32_t> arcElder;  // the oldest leaf below each arc
  ArcForest components;
  auto startArc = [&](int32_t v, int32_t elder) {
    arcs.push_back({v, -1});
    arcElder.push_back(elder);
    return components.add();
  };
  auto before = [&graph](int32_t a, int32_t b) { return Upwards ? graph.precedes(a, b) : graph.precedes(b, a); };

  constexpr int32_t kReportEvery = 1 << 16;
  int32_t step = 0, last = -1;
  forEachInOrder([&](int32_t v) {
    if (step % kReportEvery == kReportEvery - 1) progress.advance(kReportEvery);
    int32_t oldest = -1, count = 0;
    int32_t arcsIn[16];  // the open arcs of the components v joins
    graph.template forEachSwept<Upwards>(v, [&](int32_t u) {
      const int32_t arc = components.openArc(components.find(arcOf[u]));
      if (std::find(arcsIn, arcsIn + count, arc) != arcsIn + count) return;  // met through another neighbour
      arcsIn[count++] = arc;
      if (oldest < 0 || before(arcElder[arc], oldest)) oldest = arcElder[arc];
    });
    const bool isRoot = ++step == n;
    last = v;
    if (count == 1) {
      arcOf[v] = arcsIn[0];
      return;
    }
    // A leaf starts an arc; at a saddle the arcs before it end, every younger branch dies, and
    // one arc starts (unless the saddle is the last element, the root).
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
    if (!isRoot || count == 0) {
      arcOf[v] = startArc(v, count == 0 ? v : oldest);
      components.join(arcsIn, count, arcOf[v]);
    } else {  // a root saddle belongs to the arc with the lowest start among those ending at it
      arcOf[v] = *std::min_element(arcsIn, arcsIn + count,
                                   [&](int32_t a, int32_t b) { return graph.precedes(arcs[a][0], arcs[b][0]); });
    }
  });
  // A regular root closes the one open arc, its own; a one-element graph has no arc.
  if (n == 1)
    arcs.clear();
  else if (arcs[arcOf[last]][1] < 0)
    arcs[arcOf[last]][1] = last;
  progress.advance(n % kReportEvery);
  return t;
}

// Swaps a split tree's arcs to {lower, upper} and sorts the pairs: the form sweepMergeTree returns.
void finish(MergeTree& tree, bool upwards);

// The Freudenthal grid's merge tree swept in `slabs` slabs along z at once, then joined along
// their faces (merge_tree_slabs.cpp). The same tree as one sweep of the whole grid.
MergeTree sweepInSlabs(const Volume& volume, const VertexOrder& order, bool upwards, int slabs, Progress& progress);

}  // namespace topovol::sweep
