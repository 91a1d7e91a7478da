// Filling in a scene from its data.
#include "render/scene/scene_defaults.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "render/scene/camera.h"
#include "render/scene/scene_edit.h"
#include "render/scene/scene_segments.h"

namespace topovol {

namespace {

constexpr int kFitBins = 256;
constexpr float kSeen = 0.01f;  // the opacity from which a voxel counts as shown, for the framing

std::vector<int64_t> valueHistogram(const SceneData& d) {
  const auto& range = d.topology.valueRange;
  const std::vector<int64_t> perSegment = segmentHistograms(d.volume, d.segmentation, kFitBins, range[0], range[1]);
  std::vector<int64_t> all(kFitBins, 0);
  for (size_t i = 0; i < perSegment.size(); ++i) all[i % kFitBins] += perSegment[i];
  return all;
}

// The index box of the voxels shown with an opacity of at least kSeen: {min, max} inclusive, or min > max.
using IndexBox = std::array<std::array<int64_t, 3>, 2>;

IndexBox shownBox(const Scene& scene, const SceneData& d) {
  const size_t count = d.segmentation.segments.size();
  const std::vector<GroupId> groups = segmentGroups(scene, count);
  const std::vector<char> shown = shownSegments(scene, count);
  const Volume& v = d.volume;
  const IndexBox empty{{{v.dims[0], v.dims[1], v.dims[2]}, {-1, -1, -1}}};
  auto join = [](IndexBox a, const IndexBox& b) {
    for (int k = 0; k < 3; ++k) a[0][k] = std::min(a[0][k], b[0][k]), a[1][k] = std::max(a[1][k], b[1][k]);
    return a;
  };
  return tbb::parallel_reduce(
      tbb::blocked_range<int64_t>(0, v.dims[2]), empty,
      [&](const tbb::blocked_range<int64_t>& zs, IndexBox box) {
        for (int64_t z = zs.begin(); z < zs.end(); ++z)
          for (int64_t y = 0; y < v.dims[1]; ++y)
            for (int64_t x = 0; x < v.dims[0]; ++x) {
              const int64_t i = (z * v.dims[1] + y) * v.dims[0] + x;
              const uint32_t s = d.segmentation.voxelSegment[size_t(i)];
              if (!shown[s] || evaluate(groupTransferFunction(scene, groups[s]), v.valueAt(i)).alpha < kSeen) continue;
              box = join(box, {{{x, y, z}, {x, y, z}}});
            }
        return box;
      },
      join);
}

}  // namespace

TransferFunction fittedTransferFunction(const std::vector<int64_t>& histogram, double lo, double hi) {
  const int bins = int(histogram.size());
  if (bins < 2 || !(hi > lo)) return rampTransferFunction(lo, hi);
  // Otsu's threshold: the split of the bins that maximises the variance between the two classes.
  double total = 0, sum = 0;
  for (int b = 0; b < bins; ++b) total += double(histogram[size_t(b)]), sum += b * double(histogram[size_t(b)]);
  double below = 0, belowSum = 0, best = -1;
  int split = 0;
  for (int b = 0; b + 1 < bins; ++b) {
    below += double(histogram[size_t(b)]);
    belowSum += b * double(histogram[size_t(b)]);
    const double above = total - below;
    if (below == 0 || above == 0) continue;
    const double d = belowSum / below - (sum - belowSum) / above, between = below * above * d * d;
    if (between > best) best = between, split = b;
  }
  if (best <= 0) return rampTransferFunction(lo, hi);
  const int peak = int(std::max_element(histogram.begin(), histogram.end()) - histogram.begin());
  const double t = lo + (split + 1) * (hi - lo) / bins;
  TransferFunction tf;
  if (peak <= split)  // the background (the most common values) below the split: features above it
    tf.opacity = {{lo, 0}, {t, 0}, {hi, 0.2}};
  else
    tf.opacity = {{lo, 0.2}, {t, 0}, {hi, 0}};
  setColorMap(tf, "viridis", lo, hi);
  return tf;
}

void completeScene(Scene& scene, const SceneData& d) {
  const auto& range = d.topology.valueRange;
  if (scene.suggestedPersistence) {
    const double span = range[1] / 2 - range[0] / 2;  // halves: ±DBL_MAX ranges
    scene.persistence = span > 0 ? std::clamp(d.threshold / 2 / span, 0.0, 1.0) : 0;
    scene.relative = true;
    scene.suggestedPersistence = false;
  }
  if (scene.render.stepFromSpacing) {
    const auto& sp = d.volume.spacing;
    scene.render.step = std::clamp(std::min({sp[0], sp[1], sp[2]}), 1e-6, 1e6);
    scene.render.stepFromSpacing = false;
  }
  if (scene.defaultTransferFunction.opacity.empty())
    scene.defaultTransferFunction = fittedTransferFunction(valueHistogram(d), range[0], range[1]);
  if (scene.camera) return;
  const IndexBox box = shownBox(scene, d);
  if (box[0][0] > box[1][0]) {
    scene.camera = frameVolume(d.volume);
    return;
  }
  const Volume& v = d.volume;
  std::array<Vec3, 2> world;
  for (int k = 0; k < 3; ++k) {
    const double ends[2] = {v.origin[k] + (double(box[0][k]) - 0.5) * v.spacing[k],
                            v.origin[k] + (double(box[1][k]) + 0.5) * v.spacing[k]};
    world[0][k] = std::min(ends[0], ends[1]);
    world[1][k] = std::max(ends[0], ends[1]);
  }
  scene.camera = frameBox(world);
}

}  // namespace topovol
