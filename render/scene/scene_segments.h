// What a scene says about each segment at its threshold: which transfer function it takes and
// whether it is shown. The renderer and the export read the scene through these.
#pragma once

#include <cstdint>
#include <vector>

#include "render/scene/scene_description.h"

namespace topovol {

// Per segment, its group. Throws InputError naming the scene and the key for a group or `hidden`
// entry that names no segment (there are `segmentCount`) and for a segment in two groups.
std::vector<GroupId> segmentGroups(const Scene& scene, size_t segmentCount);

// Per segment, 1 unless the scene hides it.
std::vector<char> shownSegments(const Scene& scene, size_t segmentCount);

// The transfer function of a group, and its name ("" for the default).
const TransferFunction& groupTransferFunction(const Scene& scene, GroupId g);
TransferFunction& groupTransferFunction(Scene& scene, GroupId g);
const std::string& groupName(const Scene& scene, GroupId g);

}  // namespace topovol
