// What a scene's description turns into before anything is drawn: its volume, the tree of that
// volume and the segmentation at the scene's threshold. `topovol render`, the window and the export
// all start here.
#pragma once

#include "render/scene.h"
#include "topology/topology.h"

namespace topovol {

struct SceneData {
  Volume volume;
  Topology topology;
  double threshold = 0;  // absolute
  Segmentation segmentation;  // with per-voxel ids
};

// Loads or generates the volume, computes the scene's tree and segments it at the scene's
// persistence threshold, reporting each stage to `progress`. Throws InputError for a bad volume,
// Cancelled when `progress` is cancelled.
SceneData prepareScene(const Scene& scene, Progress& progress = noProgress());

}  // namespace topovol
