// The scene's volume, tree and segmentation, as the CLI, the window and the export need them.
#include "render/scene/scene_data.h"

#include <chrono>

namespace topovol {

namespace {
double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double absoluteOf(const Topology& topology, double persistence, bool relative) {
  return relative ? absoluteThreshold(topology, persistence) : persistence;
}
}  // namespace

Segmentation segmentTopology(const Topology& topology, double persistence, bool relative, double* threshold) {
  const double absolute = absoluteOf(topology, persistence, relative);
  if (threshold) *threshold = absolute;
  return segmentAtThreshold(topology.tree, topology.pruning, absolute, true);
}

SceneData prepareScene(const Scene& scene, Progress& progress, Resegment resegment) {
  SceneData d;
  progress.begin("reading the volume");
  auto start = std::chrono::steady_clock::now();
  d.volume = loadSceneVolume(scene);
  d.loadSeconds = secondsSince(start);
  d.topology = computeTopology(d.volume, scene.tree, scene.mesh, progress);
  progress.begin("segmenting");
  start = std::chrono::steady_clock::now();
  d.threshold = scene.suggestedPersistence ? suggestedThreshold(d.topology)
                                           : absoluteOf(d.topology, scene.persistence, scene.relative);
  Tree& tree = d.topology.tree;
  d.segmentation = resegment == Resegment::Yes ? segmentAtThreshold(tree, d.topology.pruning, d.threshold, true)
                                               : segmentOnce(tree, d.topology.pruning, d.threshold);
  d.segmentSeconds = secondsSince(start);
  return d;
}

}  // namespace topovol
