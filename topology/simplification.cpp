// Leaf pruning by persistence, and segmentations at a threshold.
#include "topology/simplification.h"

#include <algorithm>
#include <numeric>
#include <queue>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace topovol {

namespace {

// The tree being pruned: live arcs, and for every node the slots of its incident arcs. A merged
// arc takes over the slots of the two it replaces, so a node's slot count never grows.
class PruningState {
 public:
  explicit PruningState(const Tree& tree, PruningSequence& h) : tree_(tree), h_(h) {
    const auto nodeCount = tree.nodes.size();
    slotBegin_.assign(nodeCount + 1, 0);
    for (const auto& a : tree.arcs) {
      ++slotBegin_[a.lowerNode + 1];
      ++slotBegin_[a.upperNode + 1];
    }
    std::partial_sum(slotBegin_.begin(), slotBegin_.end(), slotBegin_.begin());
    slots_.resize(slotBegin_.back());
    std::vector<int32_t> fill(slotBegin_.begin(), slotBegin_.end() - 1);
    up_.assign(nodeCount, 0);
    down_.assign(nodeCount, 0);
    // Room for every arc and event at once (no copy when growing, no slack): a merge removes a node
    // that has arcs on both sides and adds an arc, and each prune or merge leaves one live arc
    // fewer, so prunes + merges <= arcs - 1; a prune adds one event, a merge two more.
    std::size_t interior = 0;
    for (std::size_t k = 0; k < nodeCount; ++k) interior += slotBegin_[k + 1] - slotBegin_[k] >= 2;
    const std::size_t arcs = tree.arcs.size() + interior;
    h.arcEnds.reserve(arcs);
    h.events.reserve(tree.arcs.size() + interior);
    live_.reserve(arcs);
    absorbedBy_.reserve(arcs);
    for (int32_t a = 0; a < static_cast<int32_t>(tree.arcs.size()); ++a) {
      const auto& arc = tree.arcs[a];
      slots_[fill[arc.lowerNode]++] = a;
      slots_[fill[arc.upperNode]++] = a;
      ++up_[arc.lowerNode];
      ++down_[arc.upperNode];
      h.arcEnds.push_back({arc.lowerNode, arc.upperNode});
    }
    live_.resize(tree.arcs.size(), 1);
    absorbedBy_.resize(tree.arcs.size());
    std::iota(absorbedBy_.begin(), absorbedBy_.end(), 0);
  }

  bool live(int32_t arc) const { return live_[arc]; }
  int32_t lower(int32_t arc) const { return h_.arcEnds[arc][0]; }
  int32_t upper(int32_t arc) const { return h_.arcEnds[arc][1]; }
  double height(int32_t arc) const { return tree_.nodes[upper(arc)].value - tree_.nodes[lower(arc)].value; }
  // Height in the vertex order: the simulation-of-simplicity part of the persistence.
  int32_t rankHeight(int32_t arc) const { return tree_.nodes[upper(arc)].rank - tree_.nodes[lower(arc)].rank; }
  bool isLowerLeaf(int32_t arc) const { return down_[lower(arc)] == 0 && up_[lower(arc)] == 1; }
  bool isUpperLeaf(int32_t arc) const { return up_[upper(arc)] == 0 && down_[upper(arc)] == 1; }
  // A leaf may go where its inner node keeps another arc on the leaf's side.
  bool canPruneLower(int32_t arc) const { return isLowerLeaf(arc) && down_[upper(arc)] >= 2; }
  bool canPruneUpper(int32_t arc) const { return isUpperLeaf(arc) && up_[lower(arc)] >= 2; }

  template <class F> void forEachLiveArc(int32_t node, F&& f) const {
    for (int32_t s = slotBegin_[node]; s < slotBegin_[node + 1]; ++s)
      if (live_[slots_[s]]) f(slots_[s]);
  }

  // Removes leaf `arc` from its inner node; returns the arc made if that node was merged away, else -1.
  int32_t prune(int32_t arc, bool upperLeaf, double key) {
    const int32_t inner = upperLeaf ? lower(arc) : upper(arc);
    live_[arc] = 0;
    (upperLeaf ? up_ : down_)[inner]--;
    if (up_[inner] == 1 && down_[inner] == 1) {
      const int32_t merged = mergeAt(inner, key);
      absorb(arc, merged, key);
      return merged;
    }
    // The node stays critical: the pruned voxels join the arc that holds the node's own vertex,
    // so the segment stays connected; if that is the leaf itself, the node's first arc on the other
    // side (else on the same side).
    int32_t target = liveArcOf(tree_.nodes[inner].arc);
    if (target == arc) {
      int32_t other = -1, same = -1;
      forEachLiveArc(inner, [&](int32_t a) {
        const bool onLeafSide = upperLeaf ? lower(a) == inner : upper(a) == inner;
        int32_t& pick = onLeafSide ? same : other;
        if (pick < 0 || a < pick) pick = a;
      });
      target = other >= 0 ? other : same;
    }
    absorb(arc, target, key);
    return -1;
  }

  int32_t innerOf(int32_t arc, bool upperLeaf) const { return upperLeaf ? lower(arc) : upper(arc); }

 private:
  // Replaces the two arcs of a node left regular by one arc; returns its id.
  int32_t mergeAt(int32_t node, double key) {
    int32_t below = -1, above = -1;
    forEachLiveArc(node, [&](int32_t a) { (upper(a) == node ? below : above) = a; });
    const int32_t merged = static_cast<int32_t>(h_.arcEnds.size());
    h_.arcEnds.push_back({lower(below), upper(above)});
    live_.push_back(1);
    absorbedBy_.push_back(merged);
    live_[below] = live_[above] = 0;
    replaceSlot(lower(below), below, merged);
    replaceSlot(upper(above), above, merged);
    absorb(below, merged, key);
    absorb(above, merged, key);
    return merged;
  }
  void absorb(int32_t arc, int32_t into, double key) {
    h_.events.push_back({arc, into, key});
    absorbedBy_[arc] = into;
  }
  // The live arc that arc `a` has become part of.
  int32_t liveArcOf(int32_t a) {
    while (absorbedBy_[a] != a) {
      absorbedBy_[a] = absorbedBy_[absorbedBy_[a]];
      a = absorbedBy_[a];
    }
    return a;
  }
  void replaceSlot(int32_t node, int32_t from, int32_t to) {
    for (int32_t s = slotBegin_[node]; s < slotBegin_[node + 1]; ++s)
      if (slots_[s] == from) slots_[s] = to;
  }

  const Tree& tree_;
  PruningSequence& h_;
  std::vector<int32_t> slotBegin_, slots_, absorbedBy_;
  std::vector<uint8_t> up_, down_, live_;
};

// Leaves are pruned by persistence, equal values broken by the vertex order (simulation of
// simplicity), so that the elder leaf of a plateau survives as in the pairs.
struct Candidate {
  double height;
  int32_t rankHeight;
  int32_t arc;
  bool operator>(const Candidate& o) const {
    return std::tie(height, rankHeight, arc) > std::tie(o.height, o.rankHeight, o.arc);
  }
};

}  // namespace

PruningSequence pruningSequence(const Tree& tree) {
  PruningSequence h;
  h.treeArcCount = static_cast<int32_t>(tree.arcs.size());
  PruningState state(tree, h);
  if (tree.arcs.size() <= 1) return h;
  const bool lowerLeaves = tree.type != TreeType::Split;
  const bool upperLeaves = tree.type != TreeType::Join;
  // The global minimum and maximum (first and last node) are the elders of every pair: their
  // leaves stay, so a contour tree simplifies down to its global branch.
  const int32_t globalMax = static_cast<int32_t>(tree.nodes.size()) - 1;
  auto prunable = [&](int32_t a, bool& upperLeaf) {
    if (upperLeaves && state.canPruneUpper(a) && state.upper(a) != globalMax) return upperLeaf = true;
    upperLeaf = false;
    return lowerLeaves && state.canPruneLower(a) && state.lower(a) != 0;
  };

  // An arc's height never changes (merging makes a new arc), and a leaf that cannot be pruned
  // now never can be: each arc enters the queue once at most.
  std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>> queue;
  std::vector<uint8_t> queued;
  auto offer = [&](int32_t a) {
    if (static_cast<std::size_t>(a) >= queued.size()) queued.resize(a + 1, 0);
    bool upperLeaf;
    if (queued[a] || !state.live(a) || !prunable(a, upperLeaf)) return;
    queued[a] = 1;
    queue.push({state.height(a), state.rankHeight(a), a});
  };
  for (int32_t a = 0; a < h.treeArcCount; ++a) offer(a);
  double key = 0;
  while (!queue.empty()) {
    const Candidate c = queue.top();
    queue.pop();
    bool upperLeaf;
    if (!state.live(c.arc) || !prunable(c.arc, upperLeaf)) continue;
    key = std::max(key, c.height);
    const int32_t inner = state.innerOf(c.arc, upperLeaf);
    const int32_t merged = state.prune(c.arc, upperLeaf, key);
    if (merged >= 0) {
      offer(merged);
      // The merged arc's ends may now hold prunable leaves beside it.
      state.forEachLiveArc(state.lower(merged), offer);
      state.forEachLiveArc(state.upper(merged), offer);
    } else {
      state.forEachLiveArc(inner, offer);
    }
  }
  return h;
}

namespace {

// What each arc lives on as at threshold t. The events below t are a prefix, since keys never
// decrease; each arc is absorbed once at most, into an arc that lives longer: walking the events
// backwards, an arc absorbed by an applied event lives on as whatever its absorber lives on as.
LargeVector<int32_t> liveArcs(const PruningSequence& h, double threshold) {
  const auto applied =
      static_cast<int32_t>(std::lower_bound(h.events.begin(), h.events.end(), threshold,
                                            [](const PruningEvent& e, double t) { return e.key < t; }) -
                           h.events.begin());
  LargeVector<int32_t> liveAs(h.arcEnds.size());
  std::iota(liveAs.begin(), liveAs.end(), 0);
  for (int32_t e = applied - 1; e >= 0; --e) liveAs[h.events[e].absorbed] = liveAs[h.events[e].into];
  return liveAs;
}

// The segment of each live arc that some tree arc lives on as, numbered in the order of its first
// tree arc (so at threshold 0 segment k is arc k); -1 for the others. Returns the segment count.
int32_t numberSegments(const PruningSequence& h, const LargeVector<int32_t>& liveAs, LargeVector<int32_t>& segmentOf) {
  segmentOf.assign(h.arcEnds.size(), -1);
  int32_t count = 0;
  for (int32_t a = 0; a < h.treeArcCount; ++a)
    if (segmentOf[liveAs[a]] < 0) segmentOf[liveAs[a]] = count++;
  return count;
}

// The segments and each tree arc's segment at threshold t, without per-voxel ids.
Segmentation segmentArcs(const Tree& tree, const PruningSequence& h, double threshold) {
  Segmentation s;
  s.threshold = threshold;
  const LargeVector<int32_t> liveAs = liveArcs(h, threshold);
  LargeVector<int32_t> segmentOf;
  s.segments.resize(numberSegments(h, liveAs, segmentOf));
  LargeVector<uint8_t> up(tree.nodes.size(), 0), down(tree.nodes.size(), 0);
  s.arcSegment.resize(h.treeArcCount);
  for (int32_t a = 0; a < h.treeArcCount; ++a) {
    const int32_t live = liveAs[a];
    Segment& seg = s.segments[segmentOf[live]];
    if (seg.lowerNode < 0) {  // the segment's first tree arc
      const auto& [lower, upper] = h.arcEnds[live];
      seg.lowerNode = lower;
      seg.upperNode = upper;
      ++up[lower];
      ++down[upper];
    }
    s.arcSegment[a] = segmentOf[live];
    seg.stats.add(tree.arcs[a].stats);
  }
  // Node types in the simplified tree.
  auto typeOf = [&](int32_t node) { return classifyNode(down[node], up[node]); };
  for (auto& seg : s.segments) {
    seg.lowerType = typeOf(seg.lowerNode);
    seg.upperType = seg.upperNode == seg.lowerNode ? NodeType::Maximum : typeOf(seg.upperNode);
    seg.lowerRank = tree.nodes[seg.lowerNode].rank;
    seg.upperRank = tree.nodes[seg.upperNode].rank;
    seg.lowerValue = tree.nodes[seg.lowerNode].value;
    seg.upperValue = tree.nodes[seg.upperNode].value;
  }
  return s;
}

// out[v] = arcSegment[vertexArc[v]] for every voxel; out may be vertexArc itself.
void labelVoxels(const LargeVector<int32_t>& vertexArc, const LargeVector<int32_t>& arcSegment,
                 LargeVector<int32_t>& out) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, vertexArc.size(), 1 << 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t v = r.begin(); v < r.end(); ++v) out[v] = arcSegment[vertexArc[v]];
                    });
}

}  // namespace

int32_t segmentCount(const PruningSequence& pruning, double threshold) {
  LargeVector<int32_t> segmentOf;
  return numberSegments(pruning, liveArcs(pruning, threshold), segmentOf);
}

Segmentation segmentAtThreshold(const Tree& tree, const PruningSequence& h, double threshold, bool perVoxel) {
  Segmentation s = segmentArcs(tree, h, threshold);
  if (perVoxel) {
    s.voxelSegment.resize(tree.vertexArc.size());
    labelVoxels(tree.vertexArc, s.arcSegment, s.voxelSegment);
  }
  return s;
}

Segmentation segmentOnce(Tree& tree, const PruningSequence& h, double threshold) {
  Segmentation s = segmentArcs(tree, h, threshold);
  labelVoxels(tree.vertexArc, s.arcSegment, tree.vertexArc);
  s.voxelSegment = std::move(tree.vertexArc);
  tree.vertexArc = {};
  return s;
}

std::vector<int64_t> segmentHistograms(const Volume& volume, const Segmentation& s, int bins, double lo, double hi) {
  std::vector<int64_t> counts(s.segments.size() * bins, 0);
  // In halves, so that a range of ±DBL_MAX does not overflow (the same bins otherwise).
  const double scale = hi > lo ? bins / (hi / 2 - lo / 2) : 0.0;
  visitValues(volume, [&](const auto* values) {
    for (int64_t v = 0, n = volume.voxelCount(); v < n; ++v) {
      const double at = (static_cast<double>(values[v]) / 2 - lo / 2) * scale;
      const int bin = at >= bins ? bins - 1 : at > 0 ? static_cast<int>(at) : 0;  // NaN: the first
      ++counts[static_cast<std::size_t>(s.voxelSegment[v]) * bins + bin];
    }
  });
  return counts;
}

}  // namespace topovol
