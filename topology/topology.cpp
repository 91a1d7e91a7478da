// The topology pipeline: sort, sweeps, merge, node-level tree, pruning sequence.
#include "topology/topology.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "topology/base/base.h"
#include "topology/contour_tree.h"
#include "topology/extrema.h"
#include "topology/interpolant_mesh.h"
#include "topology/merge_tree.h"

namespace topovol {

namespace {
// Free per-voxel blocks kept between stages: each later stage reuses a few arrays of the sizes
// the sweeps and the merge freed; more would only stay resident.
constexpr std::size_t kKeptBlocksOfASize = 1;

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

// The sweeps, the contour-tree merge and the node-level tree, each step given for one mesh
// (nodesOf: a merge tree's nodes with their places in the order, as nodesInOrder gives them).
template <class Sweep, class Merge, class NodesOf, class Build>
void computeTrees(Topology& t, const std::string& source, int64_t elements, Progress& progress, Sweep&& sweep,
                  Merge&& merge, NodesOf&& nodesOf, Build&& build) {
  using Clock = std::chrono::steady_clock;
  MergeTree join, split;
  const bool both = t.type == TreeType::Contour;
  progress.begin(both ? "join and split sweeps" : std::string(treeTypeName(t.type)) + " sweep",
                 both ? 2 * elements : elements);
  auto timedSweep = [&](TreeType direction, MergeTree& out, double& seconds) {
    const auto begin = Clock::now();
    out = sweep(direction);
    seconds = secondsSince(begin);
  };
  if (t.type == TreeType::Contour)
    tbb::parallel_invoke([&] { timedSweep(TreeType::Join, join, t.times.join); },
                         [&] { timedSweep(TreeType::Split, split, t.times.split); });
  else if (t.type == TreeType::Join)
    timedSweep(TreeType::Join, join, t.times.join);
  else
    timedSweep(TreeType::Split, split, t.times.split);

  t.pairs.reserve(join.pairs.size() + split.pairs.size() + 1);  // and the global pair
  for (MergeTree* tree : {&join, &split}) {
    t.pairs.insert(t.pairs.end(), tree->pairs.begin(), tree->pairs.end());
    tree->pairs = {};
  }
  trimCachedBlocks(kKeptBlocksOfASize);  // the sweeps' union-find arrays
  const auto arcs = static_cast<int64_t>(join.arcs.size() + split.arcs.size());
  checkMemory(topologyBytesPerArc() * double(arcs), source, "the tree's " + std::to_string(arcs) + " arcs");
  auto start = Clock::now();
  if (t.type == TreeType::Contour) {
    progress.begin("merging the join and split trees");
    ContourTreeArcs contour = merge(std::move(join), std::move(split));
    t.times.merge = secondsSince(start);
    releaseCachedBlocks();  // the arcs need a byte a voxel: fresh pages cost less than a kept block
    progress.begin("building the arcs");
    start = Clock::now();
    t.tree = build(std::move(contour.vertexArc), contour.arcs, contour.nodes);
  } else {
    MergeTree& tree = t.type == TreeType::Join ? join : split;
    progress.begin("building the arcs");
    t.tree = build(std::move(tree.vertexArc), tree.arcs, nodesOf(tree.arcs));
  }
  t.times.build = secondsSince(start);
  trimCachedBlocks(kKeptBlocksOfASize);
}

// Before the sort, what the sort and the sweeps need: bytes a voxel, and on the Freudenthal mesh
// bytes an arc of the sweeps' own arrays (about 55 measured on white noise, README) for the most
// arcs the trees can have, two an extremum (a merge tree's leaves and its saddles). The extrema are
// counted only where a bound of every voxel an extremum would not fit. (The later stages' bytes an
// arc are checked once the sweeps have counted the arcs, against the memory then available.)
void checkSweepMemory(const Volume& volume, TreeType type, MeshConvention mesh, Progress& progress) {
  constexpr double kSweepBytesPerArc = 64;
  const double voxels = double(volume.voxelCount()), perVoxel = topologyBytesPerVoxel(mesh) * voxels;
  checkMemory(perVoxel, volume.source, "the tree");
  if (mesh != MeshConvention::Freudenthal || perVoxel + kSweepBytesPerArc * 2 * voxels <= double(memoryAvailable()))
    return;
  progress.begin("counting the extrema");
  const ExtremaCount count = countExtrema(volume);
  const int64_t extrema = (type == TreeType::Split ? 0 : count.minima) + (type == TreeType::Join ? 0 : count.maxima);
  checkMemory(perVoxel + kSweepBytesPerArc * 2 * double(extrema), volume.source,
              "the sweeps and up to " + std::to_string(2 * extrema) + " arcs (" + std::to_string(extrema) +
                  " extrema)");
}

}  // namespace

double topologyBytesPerVoxel(MeshConvention mesh) {
  // The sort's and the sweeps' peak per voxel beyond the volume, with some slack over the most
  // measured (README, "Sweeps in slabs, and memory by stage": 18.6 on a noisy float field); the
  // trilinear mesh's in the ratio measured before (44 to 28).
  return mesh == MeshConvention::Freudenthal ? 20 : 32;
}

double topologyBytesPerArc() {
  // What the merge, the tree (24 bytes a node, 56 an arc), the pruning sequence and a segmentation
  // add to the sweeps' per-voxel arrays, per arc of the join and split trees, with slack (README).
  return 256;
}

Topology computeTopology(const Volume& volume, TreeType type, MeshConvention mesh, Progress& progress) {
  using Clock = std::chrono::steady_clock;
  checkSweepMemory(volume, type, mesh, progress);
  Topology t;
  t.type = type;
  t.mesh = mesh;
  t.valueRange = valueRange(volume);
  progress.begin("sorting the values");
  auto start = Clock::now();
  VertexOrder vo = sortVertices(volume);
  releaseCachedBlocks();  // the sort's scratch arrays, of sizes no later stage asks for
  t.times.sort = secondsSince(start);
  // The global extrema are voxels in either mesh: the interpolant has no extremum between them.
  const PersistencePair global = globalPair(volume, vo);

  if (mesh == MeshConvention::Freudenthal) {
    // The contour tree's two sweeps run side by side: each takes half the threads' slabs.
    const int threads = tbb::this_task_arena::max_concurrency();
    const int slabs = slabCount(volume, type == TreeType::Contour ? (threads + 1) / 2 : threads);
    const auto freeOrder = [&] {
      vo = {};
      releaseCachedBlocks();
    };
    computeTrees(
        t, volume.source, volume.voxelCount(), progress,
        [&](TreeType direction) { return sweepMergeTree(volume, vo, direction, progress, slabs); },
        [&](MergeTree&& join, MergeTree&& split) {
          // The nodes hold their places in the order; what follows needs no per-voxel array but
          // the trees' and the segmentation's.
          const auto nodes = nodesInOrder({&join.arcs, &split.arcs}, vo);
          freeOrder();
          return mergeContourTree(std::move(join), std::move(split), nodes, volume);
        },
        [&](const auto& arcs) {
          auto nodes = nodesInOrder({&arcs}, vo);
          freeOrder();
          return nodes;
        },
        [&](LargeVector<int32_t>&& arcOf, const auto& arcs, const auto& nodes) {
          return buildTree(type, std::move(arcOf), arcs, nodes, volume);
        });
  } else {
    progress.begin("finding the interpolant's saddles");
    start = Clock::now();
    InterpolantMesh interpolant(volume, vo);
    vo = {};  // the mesh has its own order, over voxels and saddles
    t.times.saddles = secondsSince(start);
    computeTrees(
        t, volume.source, interpolant.elementCount(), progress,
        [&](TreeType direction) { return sweepMergeTree(interpolant, direction, progress); },
        [&](MergeTree&& join, MergeTree&& split) {
          return mergeContourTree(std::move(join), std::move(split), interpolant);
        },
        [&](const auto& arcs) { return nodesInOrder({&arcs}, interpolant.order()); },
        [&](LargeVector<int32_t>&& arcOf, const auto& arcs, const auto& nodes) {
          return buildTree(type, std::move(arcOf), arcs, nodes, volume, interpolant.saddles());
        });
    t.saddles = std::move(interpolant).releaseSaddles();
  }
  if (type == TreeType::Contour) t.pairs.push_back(global);
  sortPairs(t.pairs);

  progress.begin("pruning order");
  start = Clock::now();
  t.pruning = pruningSequence(t.tree);
  t.times.pruning = secondsSince(start);
  trimCachedBlocks(kKeptBlocksOfASize);
  return t;
}

std::array<double, 3> elementPosition(const Topology& topology, const Volume& volume, int32_t element) {
  const Dims& d = volume.dims;
  if (element >= volume.voxelCount()) return saddlePosition(volume, topology.saddles[element - volume.voxelCount()]);
  return {double(element % d[0]), double(element / d[0] % d[1]), double(element / (d[0] * d[1]))};
}

double absoluteThreshold(const Topology& topology, double fraction) {
  // In halves, so that a range of ±DBL_MAX does not overflow (the same bits otherwise).
  const double half = topology.valueRange[1] / 2 - topology.valueRange[0] / 2;
  return std::min(fraction * half * 2, std::numeric_limits<double>::max());
}

}  // namespace topovol
