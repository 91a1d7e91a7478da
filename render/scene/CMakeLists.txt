# The scene room: what is shown and how. The scene description and its JSON files, transfer
# functions, edits, the segment -> group map, the camera, and prepareScene (volume -> tree ->
# threshold -> segments), which the command line, the window and the export all start from.
add_library(topovol_scene STATIC
  camera.cpp
  scene_data.cpp
  scene_defaults.cpp
  scene_edit.cpp
  render_file.cpp
  scene_file.cpp
  scene_segments.cpp
  transfer_function.cpp
)
target_include_directories(topovol_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_scene PUBLIC topovol_topology PRIVATE nlohmann_json::nlohmann_json)
