// What a scene's description turns into before anything is drawn: its volume, the tree of that
// volume and the segmentation at the scene's threshold. `topovol analyze`, `render` and `export` and
// the window all start here.
#pragma once

#include "render/scene/scene_description.h"
#include "topology/topology.h"

namespace topovol {

struct SceneData {
  Volume volume;
  Topology topology;
  double threshold = 0;                        // absolute
  Segmentation segmentation;                   // with per-voxel ids
  double loadSeconds = 0, segmentSeconds = 0;  // the topology's stages are in topology.times
};

// The segmentation of `topology` at `persistence` (a fraction of the value range when `relative`),
// with per-voxel ids; `threshold`, if given, receives the absolute threshold.
Segmentation segmentTopology(const Topology& topology, double persistence, bool relative, double* threshold = nullptr);

// Whether the tree will be segmented again (the window re-thresholds). If not, the segmentation
// takes the tree's per-voxel arcs (segmentOnce: 4 bytes a voxel less at the peak), and
// topology.tree.vertexArc is left empty.
enum class Resegment { Yes, No };

// Loads or generates the volume, computes the scene's tree and segments it at the scene's
// persistence threshold (or the suggested one), reporting each stage to `progress`. Throws InputError for a bad volume,
// Cancelled when `progress` is cancelled.
SceneData prepareScene(const Scene& scene, Progress& progress = noProgress(), Resegment resegment = Resegment::Yes);

}  // namespace topovol
