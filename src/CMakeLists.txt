# The topovol command line.
add_executable(topovol
  analysis_files.cpp
  analyze_command.cpp
  export_command.cpp
  generate_command.cpp
  main.cpp
  render_command.cpp
)
target_include_directories(topovol PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol PRIVATE topovol_topology topovol_render topovol_ui CLI11::CLI11 nlohmann_json::nlohmann_json)
