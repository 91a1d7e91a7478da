# The render library: everything OpenVDB (and later Embree and the ray marcher) touches.
add_library(topovol_render
  transfer_function.cpp
  scene_file.cpp
  vdb_volume.cpp
  volume_file.cpp
)
target_include_directories(topovol_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_render PUBLIC topovol_topology PRIVATE OpenVDB::openvdb nlohmann_json::nlohmann_json)
