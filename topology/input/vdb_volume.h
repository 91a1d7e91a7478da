// Reading a scalar grid of an OpenVDB file as a dense volume (OpenVDB stays inside the .cpp).
#pragma once

#include <string>

#include "topology/input/volume.h"

namespace topovol {

// Reads the float (or double) grid `gridName`; if the name is empty, a float grid `value` (what
// `topovol export` writes the raw scalar to), else the first float or double grid; over
// its active bounding box; inactive voxels take the grid's background value. Spacing and origin
// come from the grid's transform. Throws InputError naming the file for a file that is not VDB,
// a missing grid, an empty grid, or NaN/Inf values.
Volume readVdbVolume(const std::string& path, const std::string& gridName = "", const WorkAfterLoad& work = {});

}  // namespace topovol
