// A merge tree swept in slabs side by side, then joined (after Morozov & Weber's distributed merge
// trees). Each slab's own tree is cut down to its kept vertices (its nodes and both faces), each
// joined to the next kept vertex after it on the slab's tree; with the grid's edges between
// neighbouring slabs' faces, this reduced graph has the grid's sublevel-set components, so one
// sweep over it gives the grid's nodes, arcs and pairs. Every other vertex then takes the arc, on
// the way up from the last kept vertex before it on its slab's arc, that holds its value.
//
// A slab reads only its own values and the global order, and hands on only its kept vertices and
// their chain edges; faces meet faces. Slabs in separate processes would exchange just these.
#include <algorithm>
#include <numeric>

#include <tbb/parallel_for.h>

#include "topology/merge_sweep.h"

namespace topovol::sweep {

namespace {

// Layers [z0, z1) of the grid: vertices [base, base + count), kept vertices [keptBase, keptBase +
// kept.size()) in the reduced graph, in the order of their ids: the first face, the nodes between,
// the last face.
struct Slab {
  int64_t z0 = 0, z1 = 0, base = 0, count = 0, layer = 0;
  int32_t keptBase = 0;
  std::vector<int32_t> kept;                 // local ids, ascending
  std::vector<int32_t> keptFrom;             // per block of kBlock local ids, its first kept index
  std::vector<int32_t> inSweepOrder;         // its kept vertices' reduced ids, in sweep order
  std::vector<std::array<int32_t, 2>> arcs;  // its own tree's arcs, {first, last} in sweep order
  bool onFace(int32_t local) const { return local < layer || local >= count - layer; }
  int32_t reducedOf(int32_t local) const {
    if (local < layer) return keptBase + local;
    if (local >= count - layer) return keptBase + int32_t(kept.size() - (count - local));
    const auto from = kept.begin() + keptFrom[local / kBlock], to = kept.begin() + keptFrom[local / kBlock + 1];
    return keptBase + int32_t(std::lower_bound(from, to, local) - kept.begin());
  }
  // The kept vertices are looked up in blocks: a search over all of them would miss the cache at
  // every step.
  static constexpr int32_t kBlock = 256;
  void indexKept() {
    keptFrom.assign(count / kBlock + 2, int32_t(kept.size()));
    for (int32_t i = int32_t(kept.size()) - 1; i >= 0; --i) keptFrom[kept[i] / kBlock] = i;
    for (std::size_t b = keptFrom.size() - 1; b-- > 0;) keptFrom[b] = std::min(keptFrom[b], keptFrom[b + 1]);
  }
  bool isRoot(int32_t local, int32_t arc) const { return arcs.empty() || arcs[arc][1] == local; }
};

template <class T, bool Upwards> class SlabSweep {
 public:
  SlabSweep(const Volume& volume, const T* values, const VertexOrder& order, int slabs, MergeTree& out)
      : volume_(volume), values_(values), order_(order), mesh_(volume.dims), layer_(volume.dims[0] * volume.dims[1]),
        out_(out) {
    const int64_t depth = volume.dims[2];
    slabs_.resize(slabs);
    for (int s = 0; s < slabs; ++s) {
      Slab& slab = slabs_[s];
      slab.z0 = depth * s / slabs;
      slab.z1 = depth * (s + 1) / slabs;
      slab.base = slab.z0 * layer_;
      slab.count = (slab.z1 - slab.z0) * layer_;
      slab.layer = layer_;
    }
  }

  void run(Progress& progress) {
    out_.vertexArc.resize(volume_.voxelCount());
    tbb::parallel_for(0, int(slabs_.size()), [&](int s) { sweepSlab(slabs_[s], progress); });
    for (std::size_t s = 1; s < slabs_.size(); ++s)
      slabs_[s].keptBase = slabs_[s - 1].keptBase + int32_t(slabs_[s - 1].kept.size());
    reducedVertex_.resize(slabs_.back().keptBase + slabs_.back().kept.size());
    next_.assign(reducedVertex_.size(), -1);
    tbb::parallel_for(0, int(slabs_.size()), [&](int s) { chainSlab(slabs_[s]); });
    sweepReduced();
    assignArcs();
  }

  // The graph the reduced sweep runs on (sweepGraph's interface): reduced ids.
  int32_t elementCount() const { return int32_t(reducedVertex_.size()); }
  bool precedes(int32_t a, int32_t b) const {
    const int32_t va = reducedVertex_[a], vb = reducedVertex_[b];
    return topovol::precedes(va, values_[va], vb, values_[vb]);
  }
  double value(int32_t a) const { return double(values_[reducedVertex_[a]]); }
  template <bool, class F> void forEachSwept(int32_t a, F&& f) const {
    for (int32_t i = chainedBegin_[a]; i < chainedBegin_[a + 1]; ++i) f(chained_[i]);
    const int32_t v = reducedVertex_[a];
    const int s = slabOfReduced(a);
    const Slab& slab = slabs_[s];
    const int64_t z = v / layer_;
    if (z != slab.z0 && z != slab.z1 - 1) return;
    mesh_.forEachNeighbor(v, [&](int32_t u) {
      int32_t b;
      if (u < slab.base)  // on the face of the slab before
        b = slab.keptBase - int32_t(slab.base - u);
      else if (u >= slab.base + slab.count)
        b = slabs_[s + 1].keptBase + int32_t(u - slabs_[s + 1].base);
      else
        return;
      if (before(b, a)) f(b);
    });
  }

 private:
  bool before(int32_t a, int32_t b) const { return Upwards ? precedes(a, b) : precedes(b, a); }
  bool beforeVertex(int32_t u, int32_t v) const {
    return Upwards ? topovol::precedes(u, values_[u], v, values_[v]) : topovol::precedes(v, values_[v], u, values_[u]);
  }
  int slabOfReduced(int32_t a) const {
    return int(std::upper_bound(slabs_.begin(), slabs_.end(), a,
                                [](int32_t x, const Slab& slab) { return x < slab.keptBase; }) -
               slabs_.begin()) -
           1;
  }

  // Calls visit(local id) for the slab's vertices in sweep order, picked from the global order a
  // chunk at a time without a branch per vertex (whether a vertex is in the slab is a coin toss
  // for the branch predictor).
  template <class Visit> void forEachInSlabOrder(const Slab& slab, Visit&& visit) const {
    constexpr int64_t kChunk = 4096;
    const int64_t n = volume_.voxelCount();
    int32_t picked[kChunk];
    for (int64_t at = 0; at < n; at += kChunk) {
      const int64_t stop = std::min(n, at + kChunk);
      int64_t count = 0;
      for (int64_t i = at; i < stop; ++i) {
        const int32_t local = int32_t(order_.order[Upwards ? i : n - 1 - i] - slab.base);
        picked[count] = local;
        count += uint32_t(local) < uint32_t(slab.count);
      }
      for (int64_t j = 0; j < count; ++j) visit(picked[j]);
    }
  }

  // The slab's own tree, in local ids (arcs written to the slab's part of vertexArc; its pairs
  // are the slab's, not the grid's, and dropped), and its kept vertices: both faces and every node.
  void sweepSlab(Slab& slab, Progress& progress) {
    const Dims dims{volume_.dims[0], volume_.dims[1], slab.z1 - slab.z0};
    const FreudenthalGraph<T> graph(dims, values_ + slab.base);
    auto inOrder = [&](auto&& visit) { forEachInSlabOrder(slab, visit); };
    slab.arcs = sweepGraph<Upwards>(graph, inOrder, out_.vertexArc.data() + slab.base, progress).arcs;
    std::vector<int32_t>& kept = slab.kept;
    for (const auto& [a, b] : slab.arcs)
      for (int32_t v : {a, b})
        if (!slab.onFace(v)) kept.push_back(v);
    for (int64_t v = 0; v < slab.layer; ++v) kept.push_back(int32_t(v));  // the first face
    for (int64_t v = std::max(slab.layer, slab.count - slab.layer); v < slab.count; ++v) kept.push_back(int32_t(v));
    std::sort(kept.begin(), kept.end());
    kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
    slab.indexKept();
  }

  // In the slab's sweep order: joins each kept vertex to the next kept vertex on the slab's tree,
  // replaces each vertex's slab arc with the last kept vertex at or before it on that arc, and
  // lists the kept vertices in that order.
  void chainSlab(Slab& slab) {
    int32_t* arcOf = out_.vertexArc.data() + slab.base;
    for (std::size_t i = 0; i < slab.kept.size(); ++i) reducedVertex_[slab.keptBase + i] = int32_t(slab.base + slab.kept[i]);
    std::vector<int32_t> lastKept(slab.arcs.size(), -1);
    forEachInSlabOrder(slab, [&](int32_t local) {
      const int32_t arc = arcOf[local];
      if (slab.isRoot(local, arc)) {
        arcOf[local] = slab.reducedOf(local);
        slab.inSweepOrder.push_back(arcOf[local]);
        return;
      }
      const bool starts = slab.arcs[arc][0] == local;  // a leaf or saddle: its arc's first vertex
      if (starts || slab.onFace(local)) {
        const int32_t self = slab.reducedOf(local);
        slab.inSweepOrder.push_back(self);
        if (!starts) next_[lastKept[arc]] = self;
        lastKept[arc] = self;
      }
      arcOf[local] = lastKept[arc];
    });
    for (std::size_t arc = 0; arc < slab.arcs.size(); ++arc) next_[lastKept[arc]] = slab.reducedOf(slab.arcs[arc][1]);
  }

  // The reduced graph's tree: chain edges (each kept vertex's earlier chained vertices) and the
  // faces' edges to the neighbouring slabs.
  void sweepReduced() {
    const int32_t k = elementCount();
    chainedBegin_.assign(k + 1, 0);
    for (int32_t a = 0; a < k; ++a)
      if (next_[a] >= 0) ++chainedBegin_[next_[a] + 1];
    std::partial_sum(chainedBegin_.begin(), chainedBegin_.end(), chainedBegin_.begin());
    chained_.resize(chainedBegin_.back());
    std::vector<int32_t> fill(chainedBegin_.begin(), chainedBegin_.end() - 1);
    for (int32_t a = 0; a < k; ++a)
      if (next_[a] >= 0) chained_[fill[next_[a]]++] = a;
    next_ = {};
    const std::vector<int32_t> swept = mergeSweepOrders();
    auto inOrder = [&](auto&& visit) {
      for (int32_t a : swept) visit(a);
    };
    reducedArcOf_.resize(k);
    SweptTree tree = sweepGraph<Upwards>(*this, inOrder, reducedArcOf_.data(), noProgress());
    reducedArcs_ = std::move(tree.arcs);
    out_.arcs.reserve(reducedArcs_.size());
    for (const auto& [a, b] : reducedArcs_) out_.arcs.push_back({reducedVertex_[a], reducedVertex_[b]});
    out_.pairs = std::move(tree.pairs);
    for (PersistencePair& p : out_.pairs) {
      p.birthVertex = reducedVertex_[p.birthVertex];
      p.deathVertex = reducedVertex_[p.deathVertex];
    }
  }

  // All kept vertices in sweep order, from the slabs' lists merged pairwise.
  std::vector<int32_t> mergeSweepOrders() {
    std::vector<std::vector<int32_t>> lists;
    for (Slab& slab : slabs_) lists.push_back(std::move(slab.inSweepOrder));
    auto sweptBefore = [this](int32_t a, int32_t b) { return before(a, b); };
    while (lists.size() > 1) {
      std::vector<std::vector<int32_t>> merged((lists.size() + 1) / 2);
      tbb::parallel_for(std::size_t(0), merged.size(), [&](std::size_t i) {
        if (2 * i + 1 == lists.size()) {
          merged[i] = std::move(lists[2 * i]);
          return;
        }
        const auto& a = lists[2 * i];
        const auto& b = lists[2 * i + 1];
        merged[i].resize(a.size() + b.size());
        std::merge(a.begin(), a.end(), b.begin(), b.end(), merged[i].begin(), sweptBefore);
      });
      lists = std::move(merged);
    }
    return std::move(lists.front());
  }

  // Every vertex: from the last kept vertex at or before it on its slab arc (which chainSlab left
  // in vertexArc), the arc on the way up the reduced tree that holds it. A slab's vertices come in
  // sweep order, so an arc that ends before one of them ends before all later ones: the way up
  // skips such arcs by pointers shortened as in a union-find (path splitting), one set a slab.
  void assignArcs() {
    // Per arc, an arc above it with only ended arcs between: at first, the arc above it.
    std::vector<int32_t> above(reducedArcs_.size());
    for (std::size_t a = 0; a < above.size(); ++a) above[a] = reducedArcOf_[reducedArcs_[a][1]];
    tbb::parallel_for(0, int(slabs_.size()), [&](int s) {
      const Slab& slab = slabs_[s];
      int32_t* arcOf = out_.vertexArc.data() + slab.base;
      std::vector<int32_t> skip = above;
      forEachInSlabOrder(slab, [&](int32_t local) {
        const auto v = int32_t(slab.base + local);
        auto ended = [&](int32_t arc) { return beforeVertex(reducedVertex_[reducedArcs_[arc][1]], v); };
        int32_t arc = reducedArcOf_[arcOf[local]];
        while (ended(arc)) {
          const int32_t up = skip[arc];
          if (ended(up)) skip[arc] = skip[up];
          arc = up;
        }
        arcOf[local] = arc;
      });
    });
  }

  const Volume& volume_;
  const T* values_;
  const VertexOrder& order_;
  const GridMesh mesh_;
  const int64_t layer_;
  MergeTree& out_;
  std::vector<Slab> slabs_;
  std::vector<int32_t> reducedVertex_;          // the grid vertex of each kept vertex
  std::vector<int32_t> next_;                   // the next kept vertex on its slab's tree, or -1
  std::vector<int32_t> chainedBegin_, chained_;  // per kept vertex, the kept vertices chained to it
  std::vector<int32_t> reducedArcOf_;
  std::vector<std::array<int32_t, 2>> reducedArcs_;
};

}  // namespace

MergeTree sweepInSlabs(const Volume& volume, const VertexOrder& order, bool upwards, int slabs, Progress& progress) {
  MergeTree out;
  visitValues(volume, [&](const auto* values) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(values)>>;
    if (upwards)
      SlabSweep<T, true>(volume, values, order, slabs, out).run(progress);
    else
      SlabSweep<T, false>(volume, values, order, slabs, out).run(progress);
  });
  finish(out, upwards);
  return out;
}

}  // namespace topovol::sweep
