// The topology pipeline: sort, sweeps, merge, node-level tree, pruning sequence.
#include "topology/topology.h"

#include <chrono>

#include <tbb/parallel_invoke.h>

#include "topology/contour_tree.h"
#include "topology/merge_tree.h"

namespace topovol {

namespace {
double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

PersistencePair globalPair(const Volume& volume, const VertexOrder& vo) {
  PersistencePair p;
  p.type = PairType::Global;
  p.birthVertex = vo.order.front();
  p.deathVertex = vo.order.back();
  p.birthValue = volume.valueAt(p.birthVertex);
  p.deathValue = volume.valueAt(p.deathVertex);
  return p;
}
}  // namespace

Topology computeTopology(const Volume& volume, TreeType type) {
  using Clock = std::chrono::steady_clock;
  Topology t;
  t.type = type;
  t.valueRange = valueRange(volume);
  auto start = Clock::now();
  const VertexOrder vo = sortVertices(volume);
  t.times.sort = secondsSince(start);

  MergeTree join, split;
  auto sweep = [&](TreeType direction, MergeTree& out, double& seconds) {
    const auto begin = Clock::now();
    out = sweepMergeTree(volume, vo, direction);
    seconds = secondsSince(begin);
  };
  if (type == TreeType::Contour)
    tbb::parallel_invoke([&] { sweep(TreeType::Join, join, t.times.join); },
                         [&] { sweep(TreeType::Split, split, t.times.split); });
  else if (type == TreeType::Join)
    sweep(TreeType::Join, join, t.times.join);
  else
    sweep(TreeType::Split, split, t.times.split);

  t.pairs = std::move(join.pairs);
  t.pairs.insert(t.pairs.end(), split.pairs.begin(), split.pairs.end());
  if (type == TreeType::Contour) t.pairs.push_back(globalPair(volume, vo));
  sortPairs(t.pairs);

  start = Clock::now();
  if (type == TreeType::Contour) {
    ContourTreeArcs contour = mergeContourTree(std::move(join), std::move(split), vo, volume);
    t.times.merge = secondsSince(start);
    start = Clock::now();
    t.tree = buildTree(type, std::move(contour.vertexArc), contour.arcs, vo, volume);
  } else {
    MergeTree& merge = type == TreeType::Join ? join : split;
    t.tree = buildTree(type, std::move(merge.vertexArc), merge.arcs, vo, volume);
  }
  t.times.build = secondsSince(start);
  start = Clock::now();
  t.hierarchy = buildSimplificationHierarchy(t.tree);
  t.times.hierarchy = secondsSince(start);
  return t;
}

double absoluteThreshold(const Topology& topology, double fraction) {
  return fraction * (topology.valueRange[1] - topology.valueRange[0]);
}

}  // namespace topovol
