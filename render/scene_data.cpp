#include "render/scene_data.h"

namespace topovol {

SceneData prepareScene(const Scene& scene, const std::function<void(PrepareStage)>& onStage) {
  auto report = [&](PrepareStage stage) {
    if (onStage) onStage(stage);
  };
  SceneData d;
  report(PrepareStage::ReadVolume);
  d.volume = loadSceneVolume(scene);
  report(PrepareStage::ComputeTree);
  d.topology = computeTopology(d.volume, scene.tree, scene.mesh);
  report(PrepareStage::Segment);
  d.threshold = scene.relative ? absoluteThreshold(d.topology, scene.persistence) : scene.persistence;
  d.segmentation = segmentAtThreshold(d.topology.tree, d.topology.hierarchy, d.threshold, true);
  return d;
}

}  // namespace topovol
