// The OpenVDB grids inside a SegmentVolume, for the few .cpp files that work on them directly (the
// export). Includes OpenVDB: keep it out of headers.
#pragma once

#include <openvdb/openvdb.h>

#include "render/grids/segment_volume.h"

namespace topovol {

// The grids are in index space (voxel (i, j, k) at coordinate (i, j, k)).
struct SegmentVolume::Impl {
  int border = 1;
  Dims dims{0, 0, 0};
  openvdb::FloatGrid::Ptr values;    // active at shown voxels; inactive leaves around them
  openvdb::Int32Grid::Ptr segments;  // active at shown voxels, their segment ids
};

// Index to world for `volume` (spacing and origin); throws InputError for a spacing too fine for
// OpenVDB's transforms.
openvdb::math::Transform::Ptr worldTransform(const Volume& volume);

}  // namespace topovol
