// TopoVol's topology stage: from a volume to its tree, persistence pairs and simplification.
// This library sees a dense scalar array and the grid's neighbour rule, nothing of rendering.
#pragma once

#include <vector>

#include "topology/base/base.h"
#include "topology/input/input.h"
#include "topology/overlap.h"
#include "topology/persistence.h"
#include "topology/segment_hierarchy.h"
#include "topology/simplification.h"
#include "topology/threshold_choice.h"
#include "topology/tree.h"
#include "topology/tree_types.h"

namespace topovol {

struct StageTimes {  // seconds
  double sort = 0, saddles = 0, join = 0, split = 0, merge = 0, build = 0, pruning = 0;
};

struct Topology {
  TreeType type = TreeType::Contour;
  MeshConvention mesh = MeshConvention::Freudenthal;
  std::vector<InterpolantSaddle> saddles;  // trilinear mesh: element n + j of nodes and pairs is saddles[j]
  Tree tree;
  std::vector<PersistencePair> pairs;  // of the unsimplified tree, sorted by sortPairs
  PruningSequence pruning;
  std::array<double, 2> valueRange{0, 0};
  StageTimes times;
};

// Computes the augmented tree of `type` on the mesh `mesh`, its pairs (join: min-saddle; split:
// saddle-max; contour: both and the global min-max pair) and its pruning sequence. The
// join and split sweeps of a contour tree run in parallel. Threads come from the TBB arena;
// results do not depend on their number. Peak memory beyond the volume about 12-19 bytes a voxel
// for the sweeps on the Freudenthal mesh (topologyBytesPerVoxel, checked first, with the sweeps'
// arrays for two arcs an extremum), then up to topologyBytesPerArc an arc of the two trees
// (checked once the sweeps have counted them: noise makes an arc every few voxels); the trilinear
// mesh's saddles (about half as many as the voxels on noisy data) are elements of every stage, and
// its trees have more nodes. Throws InputError
// when either check fails. Reports each stage to `progress` (the sweeps per element) and throws
// Cancelled when it is cancelled.
Topology computeTopology(const Volume& volume, TreeType type, MeshConvention mesh = MeshConvention::Freudenthal,
                         Progress& progress = noProgress());

// The memory computeTopology expects to need per voxel beyond the volume, which it checks is
// available before it starts (and a loader can check with the volume's own, WorkAfterLoad).
double topologyBytesPerVoxel(MeshConvention mesh);
// The memory the stages after the sweeps may add per arc of the join and split trees.
double topologyBytesPerArc();

// Where a node's or pair's element lies, in voxel coordinates (a saddle's between voxels).
std::array<double, 3> elementPosition(const Topology& topology, const Volume& volume, int32_t element);

// The absolute threshold for a fraction of the value range.
double absoluteThreshold(const Topology& topology, double fraction);

}  // namespace topovol
