// What a scene may leave out, filled in from its data the same way for the window, `topovol render`
// and `export`: the persistence threshold, the step, the default transfer function and the camera.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene/scene_data.h"
#include "render/scene/scene_description.h"

namespace topovol {

// With suggestedPersistence, the threshold prepareScene chose, as a fraction of the value range;
// with stepFromSpacing, the volume's finest spacing as the step; a
// default transfer function fitted to the values' histogram if the scene has none; a camera framing
// the voxels its transfer functions show (not hidden, opacity at least 0.01; all if none) if it has none.
void completeScene(Scene& scene, const SceneData& data);

// Transparent on the background's side of Otsu's threshold of the histogram (the side holding its
// highest bin), rising to 0.2 at the other end of [lo, hi], viridis; a flat or one-valued
// histogram gets rampTransferFunction.
TransferFunction fittedTransferFunction(const std::vector<int64_t>& histogram, double lo, double hi);

}  // namespace topovol
