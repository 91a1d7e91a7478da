# The output room: images to PNG/EXR (OpenImageIO) and the scene's classification to an OpenVDB
# file for Blender.
add_library(topovol_output STATIC
  image_file.cpp
  vdb_export.cpp
)
target_include_directories(topovol_output PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_output
  PUBLIC topovol_render topovol_grids topovol_scene
  PRIVATE OpenVDB::openvdb OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
