// What a scene says about each segment at its threshold: which transfer function it takes and
// whether it is shown. The renderer and the export read the scene through these.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene/scene.h"

namespace topovol {

// Per segment, its transfer function: 0 the scene's default, g + 1 that of groups[g]. Throws
// InputError naming the scene and the key for a group or `hidden` entry that names no segment
// (there are `segmentCount`) and for a segment in two groups.
std::vector<uint32_t> segmentGroups(const Scene& scene, size_t segmentCount);

// Per segment, 1 unless the scene hides it.
std::vector<char> shownSegments(const Scene& scene, size_t segmentCount);

// The transfer function of group index g as segmentGroups numbers them.
const TransferFunction& groupTransferFunction(const Scene& scene, uint32_t g);

}  // namespace topovol
