// The OpenVDB grids inside a SegmentVolume, for the few .cpp files that work on them directly (the
// export). Includes OpenVDB: keep it out of headers.
#pragma once

#include <openvdb/openvdb.h>

#include "render/grids/segment_volume.h"

namespace topovol {

struct SegmentVolume::Impl {
  int border = 1;
  Dims dims{0, 0, 0};
  openvdb::FloatGrid::Ptr values;    // active at shown voxels; inactive leaves around them
  openvdb::Int32Grid::Ptr segments;  // active at shown voxels, their segment ids
};

}  // namespace topovol
