// Edits of a scene's transfer functions and groups, as the window's transfer-function panel and
// the viewer's script make them. Each keeps the scene valid (sorted points, opacities in [0, 1],
// every segment in at most one group), so the renderer and saveScene take the result as it is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "render/scene/scene_description.h"

namespace topovol {

// Inserts an opacity point (opacity clamped to [0, 1]) where its value sorts; returns its index.
size_t addOpacityPoint(TransferFunction& tf, double value, double opacity);

// Moves point i; its value stays between its neighbours' so the list stays sorted.
void moveOpacityPoint(TransferFunction& tf, size_t i, double value, double opacity);

// Removes point i unless it is the last one left (a transfer function needs one); false then.
bool removeOpacityPoint(TransferFunction& tf, size_t i);

// Replaces the colour with the named map stretched over [lo, hi]; false for an unknown name.
bool setColorMap(TransferFunction& tf, const std::string& name, double lo, double hi);

// A first transfer function for a volume whose values span [lo, hi]: transparent in the lowest
// tenth (air, background), rising to 0.2 at hi, viridis over the range.
TransferFunction rampTransferFunction(double lo, double hi);

// Adds a group with a copy of the default transfer function and no segments.
GroupId addGroup(Scene& scene, const std::string& name);

// Renames a group: false for the default, an empty name or one another group has.
bool renameGroup(Scene& scene, GroupId group, const std::string& name);

// Gives `segments` the transfer function of `group`, taking them out of whichever group had them.
void assignSegments(Scene& scene, GroupId group, const std::vector<uint32_t>& segments);

// The segments of `group` (the default: those in no group) among `segmentCount`.
std::vector<uint32_t> segmentsOfGroup(const Scene& scene, GroupId group, size_t segmentCount);

}  // namespace topovol
