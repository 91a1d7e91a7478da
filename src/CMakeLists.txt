# The files `analyze` writes (pairs, curve, nodes, arcs, tree JSON, segments), shared with the
# Python module.
add_library(topovol_analysis_files STATIC analysis_files.cpp)
target_include_directories(topovol_analysis_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_analysis_files PUBLIC topovol_topology PRIVATE nlohmann_json::nlohmann_json)

# The topovol command line.
add_executable(topovol
  analyze_command.cpp
  export_command.cpp
  generate_command.cpp
  main.cpp
  render_command.cpp
  resources.cpp
  status_line.cpp
)
target_include_directories(topovol PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol PRIVATE topovol_analysis_files topovol_topology topovol_render topovol_output topovol_ui CLI11::CLI11 nlohmann_json::nlohmann_json)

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

# The Python module `topovol` (pybind11): topovol/__init__.py over topovol._native, importable
# from build/python and installed into Debian's Python path. Not in sanitizer builds (an
# instrumented module needs its runtime preloaded into Python).
# Debian's Python (/usr/bin/python3, which the tests use), not whatever `python3` is first on PATH.
set(Python_EXECUTABLE /usr/bin/python3)
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG)
if(pybind11_FOUND AND NOT TOPOVOL_SANITIZERS)
  set(python_package "${PROJECT_BINARY_DIR}/python/topovol")
  pybind11_add_module(topovol_python python/module.cpp)
  set_target_properties(topovol_python PROPERTIES OUTPUT_NAME _native LIBRARY_OUTPUT_DIRECTORY "${python_package}")
  target_include_directories(topovol_python PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(topovol_python PRIVATE topovol_analysis_files topovol_render topovol_output TBB::tbb)
  configure_file(python/topovol/__init__.py "${python_package}/__init__.py" COPYONLY)
  install(TARGETS topovol_python LIBRARY DESTINATION lib/python3/dist-packages/topovol)
  install(FILES python/topovol/__init__.py DESTINATION lib/python3/dist-packages/topovol)
endif()
