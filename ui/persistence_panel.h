// The persistence plots: the persistence curve (pairs left above each threshold) and the
// persistence diagram of the current tree, each with the threshold drawn on it, the threshold
// slider and the choice of tree type and mesh convention.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "topology/topology.h"

namespace topovol {

struct PersistenceChoice {
  std::optional<double> threshold;     // a new fraction of the value range
  std::optional<TreeType> tree;        // another tree type
  std::optional<MeshConvention> mesh;  // another mesh convention
};

struct PersistencePanel {
  // Forgets the plots of the previous tree.
  void reset() { curve_.clear(), diagram_.clear(); }
  // Draws the plots (in the current ImGui window) for `topology` at threshold `fraction`;
  // `treeShown` and `meshShown` are the ones chosen (the tree may still be computing, which
  // `busy` says).
  PersistenceChoice draw(const Topology& topology, TreeType treeShown, MeshConvention meshShown, double fraction,
                         size_t segmentCount, const char* busy);

  static constexpr int kCurveSamples = 200, kDiagramPairs = 4000;

 private:
  std::vector<float> curve_;                      // log10(1 + pairs) at kCurveSamples thresholds
  std::vector<std::pair<float, float>> diagram_;  // birth, death as fractions of the range
};

}  // namespace topovol
