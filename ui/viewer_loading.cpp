// Opening a scene or volume for the window, and segmenting with histograms, off the UI thread.
#include "ui/viewer_loading.h"

#include <algorithm>
#include <cmath>

#include "render/scene/scene.h"

namespace topovol {

std::vector<float> logHistogram(const std::vector<int64_t>& histograms, const std::vector<uint32_t>& ids) {
  std::vector<double> counts(kHistogramBins, 0);
  for (uint32_t id : ids)
    for (int b = 0; b < kHistogramBins; ++b) counts[size_t(b)] += double(histograms[size_t(id) * kHistogramBins + size_t(b)]);
  const double top = std::log1p(*std::max_element(counts.begin(), counts.end()));
  std::vector<float> out(kHistogramBins);
  for (int b = 0; b < kHistogramBins; ++b) out[size_t(b)] = top > 0 ? float(std::log1p(counts[size_t(b)]) / top) : 0;
  return out;
}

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
