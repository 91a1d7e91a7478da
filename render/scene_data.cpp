#include "render/scene_data.h"

namespace topovol {

SceneData prepareScene(const Scene& scene) {
  SceneData d;
  d.volume = loadSceneVolume(scene);
  d.topology = computeTopology(d.volume, scene.tree);
  d.threshold = scene.relative ? absoluteThreshold(d.topology, scene.persistence) : scene.persistence;
  d.segmentation = segmentAtThreshold(d.topology.tree, d.topology.hierarchy, d.threshold, true);
  return d;
}

}  // namespace topovol
