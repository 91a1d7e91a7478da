# The render library: segment grids (OpenVDB), brick bounds (Embree), the ray marcher (TBB) and
# image files (OpenImageIO). Heavy headers stay in the few .cpp files that need them.
add_library(topovol_render STATIC
  brick_bvh.cpp
  camera.cpp
  image.cpp
  image_file.cpp
  ray_marcher.cpp
  renderer.cpp
  scene_data.cpp
  scene_file.cpp
  scene_edit.cpp
  scene_segments.cpp
  segment_rule.cpp
  visible_cells.cpp
  segment_volume.cpp
  transfer_function.cpp
  transfer_table.cpp
  vdb_export.cpp
)
target_include_directories(topovol_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_render
  PUBLIC topovol_topology
  PRIVATE OpenVDB::openvdb embree OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json TBB::tbb)
