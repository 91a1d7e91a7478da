// What the window computes off its UI thread when a scene or volume is opened or the threshold
// moves: the scene, its data and a segmentation with the per-segment value histograms that the
// transfer-function panel draws.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/scene/scene.h"

namespace topovol {

constexpr int kHistogramBins = 128;

struct Segmented {
  double fraction = 0;  // of the value range
  std::shared_ptr<const Segmentation> segmentation;
  std::vector<int64_t> histograms;  // kHistogramBins per segment over the value range
};

// The sum of the histograms of segments `ids` (kHistogramBins each in `histograms`), log-scaled
// to [0, 1] by its largest bin (log(1 + count)): how the panels draw value histograms.
std::vector<float> logHistogram(const std::vector<int64_t>& histograms, const std::vector<uint32_t>& ids);

// The segmentation at `fraction` (or `known`, if it has segments: already computed) and its
// histograms.
Segmented segmentAt(const Volume& volume, const Topology& topology, double fraction, Segmentation known = {});

// Everything a newly opened scene or volume brings.
struct Loaded {
  Scene scene;     // with a camera, a transfer function and a relative threshold
  SceneData data;  // its segmentation moved into `segmented`
  Segmented segmented;
};

// Opens a scene file (.json) or a volume file (loadSceneOrVolume), filled in by completeScene,
// reporting its stages to `progress`. Throws InputError naming the file, Cancelled if cancelled.
Loaded loadForViewing(const std::string& path, const std::vector<std::string>& dataDirs, const VolumeFileOptions& file,
                      Progress& progress);

}  // namespace topovol
