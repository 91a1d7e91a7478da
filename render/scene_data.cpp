// The scene's volume, tree and segmentation, as the CLI, the window and the export need them.
#include "render/scene_data.h"

namespace topovol {

SceneData prepareScene(const Scene& scene, Progress& progress) {
  SceneData d;
  progress.begin("reading the volume");
  d.volume = loadSceneVolume(scene);
  d.topology = computeTopology(d.volume, scene.tree, scene.mesh, progress);
  progress.begin("segmenting");
  d.threshold = scene.relative ? absoluteThreshold(d.topology, scene.persistence) : scene.persistence;
  d.segmentation = segmentAtThreshold(d.topology.tree, d.topology.hierarchy, d.threshold, true);
  return d;
}

}  // namespace topovol
