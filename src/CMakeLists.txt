# The topovol command line.
add_executable(topovol
  analysis_files.cpp
  analyze_command.cpp
  export_command.cpp
  generate_command.cpp
  main.cpp
  render_command.cpp
  resources.cpp
  status_line.cpp
)
target_include_directories(topovol PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol PRIVATE topovol_topology topovol_render topovol_output topovol_ui CLI11::CLI11 nlohmann_json::nlohmann_json)

# What the binary finds beside it (src/resources.h): share/topovol/ with the bundled scenes and the
# Blender script; copied into the build tree too, so build/src/topovol finds build/share/topovol.
file(GLOB bundled_scenes CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/scenes/*.json")
set(blender_script "${CMAKE_CURRENT_SOURCE_DIR}/blender/render_vdb.py")
set(build_share "${PROJECT_BINARY_DIR}/share/topovol")
add_custom_command(
  OUTPUT "${build_share}/stamp"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${build_share}/scenes" "${build_share}/blender"
  COMMAND ${CMAKE_COMMAND} -E copy ${bundled_scenes} "${build_share}/scenes/"
  COMMAND ${CMAKE_COMMAND} -E copy "${blender_script}" "${build_share}/blender/"
  COMMAND ${CMAKE_COMMAND} -E touch "${build_share}/stamp"
  DEPENDS ${bundled_scenes} "${blender_script}"
  COMMENT "Copying the bundled scenes and the Blender script to share/topovol")
add_custom_target(topovol_share ALL DEPENDS "${build_share}/stamp")
add_dependencies(topovol topovol_share)

include(GNUInstallDirs)
install(TARGETS topovol RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${bundled_scenes} DESTINATION ${CMAKE_INSTALL_DATADIR}/topovol/scenes)
install(FILES "${blender_script}" DESTINATION ${CMAKE_INSTALL_DATADIR}/topovol/blender)
install(FILES "${PROJECT_SOURCE_DIR}/README.md" DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/topovol)
