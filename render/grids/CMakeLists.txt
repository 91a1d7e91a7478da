# The grids room: a segmentation as sparse OpenVDB grids (values and segment ids over the shown
# segments' leaves) and the leaves' pool that the renderer bounds and marches. OpenVDB's headers
# stay in segment_volume.cpp and, for the export, segment_volume_grids.h.
add_library(topovol_grids STATIC
  segment_volume.cpp
)
target_include_directories(topovol_grids PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_grids PUBLIC topovol_topology PRIVATE OpenVDB::openvdb TBB::tbb)
