// Opening a scene or volume for the window, and segmenting with histograms, off the UI thread.
#include "ui/viewer_loading.h"

#include "render/scene/scene.h"

namespace topovol {

Segmented segmentAt(const Volume& volume, const Topology& t, double fraction, Segmentation known) {
  Segmented s{fraction, nullptr, {}};
  auto seg = known.segments.empty() ? std::make_shared<Segmentation>(segmentTopology(t, fraction, true))
                                    : std::make_shared<Segmentation>(std::move(known));
  s.histograms = segmentHistograms(volume, *seg, kHistogramBins, t.valueRange[0], t.valueRange[1]);
  s.segmentation = std::move(seg);
  return s;
}

Loaded loadForViewing(const std::string& path, const std::vector<std::string>& dataDirs, const VolumeFileOptions& file,
                      Progress& progress) {
  Loaded l;
  l.scene = loadSceneOrVolume(path, dataDirs, file);
  l.data = prepareScene(l.scene, progress);
  completeScene(l.scene, l.data);
  const auto& range = l.data.topology.valueRange;
  if (!l.scene.relative) {  // the window's slider works in fractions of the value range
    l.scene.persistence = range[1] > range[0] ? l.data.threshold / (range[1] - range[0]) : 0;
    l.scene.relative = true;
  }
  l.segmented = segmentAt(l.data.volume, l.data.topology, l.scene.persistence, std::move(l.data.segmentation));
  return l;
}

}  // namespace topovol
