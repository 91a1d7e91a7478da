// What a scene's description turns into before anything is drawn: its volume, the tree of that
// volume and the segmentation at the scene's threshold. `topovol render`, the window and the export
// all start here.
#pragma once

#include <functional>

#include "render/scene.h"
#include "topology/topology.h"

namespace topovol {

struct SceneData {
  Volume volume;
  Topology topology;
  double threshold = 0;  // absolute
  Segmentation segmentation;  // with per-voxel ids
};

// The steps of prepareScene, for a progress indicator.
enum class PrepareStage { ReadVolume, ComputeTree, Segment };
inline constexpr int kPrepareStages = 3;

// Loads or generates the volume, computes the scene's tree and segments it at the scene's
// persistence threshold, telling `onStage` (if set) as each step starts. Throws InputError for a
// bad volume.
SceneData prepareScene(const Scene& scene, const std::function<void(PrepareStage)>& onStage = {});

}  // namespace topovol
