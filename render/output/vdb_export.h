// What the user sees in TopoVol as an OpenVDB file that Blender renders: per shown voxel the
// opacity and colour its segment's transfer function gives it, and its value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/scene/scene.h"

namespace topovol {

struct ExportOptions {
  bool perSegment = false;  // also one float mask grid per shown segment, `segment_<id>`
};

struct ExportedGrid {
  std::string name;
  int64_t activeVoxels = 0;
};

// Writes `path` (atomically: a temporary file beside it, then renamed) with the grids, in this
// order: `value` (float, the raw scalar), `density` (float, the transfer function's opacity),
// `color` (vec3f, its colour in linear RGB), then `g` and `emission` (float, its group's
// Henyey-Greenstein g and emission; only where the shown groups' differ), then the masks. Only shown segments' voxels are
// active; inactive leaves are pruned, and constant ones of value and density made tiles. The transform is the scene's
// voxel size and origin. File metadata: topovol:tree, topovol:threshold, topovol:persistence,
// topovol:relative, topovol:volume, topovol:transfer_functions (JSON, see
// segmentTransferFunctionsJson) and topovol:view (JSON: camera, image size, background; viewJson),
// which src/blender/render_vdb.py renders with. Throws InputError naming the file or the scene.
std::vector<ExportedGrid> exportVdb(const Scene& scene, const SceneData& data, const std::string& path,
                                    const ExportOptions& options = {});

}  // namespace topovol
