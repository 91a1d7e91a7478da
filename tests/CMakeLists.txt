# Tests: one Catch2 binary per library, command-line checks, and checks against independent tools.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

# Real data and independent tools' outputs live in ../shared beside the checkout (CI has it too).
set(TOPOVOL_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "folder with data/ and reference/")
if(NOT EXISTS "${TOPOVOL_SHARED_DIR}/data/MANIFEST.md")
  message(FATAL_ERROR "The tests need the shared data: no ${TOPOVOL_SHARED_DIR}/data/MANIFEST.md. "
                      "Set -DTOPOVOL_SHARED_DIR=... or -DBUILD_TESTING=OFF.")
endif()

# One Catch2 binary per room, linking only that room's library (and what it links), its cases
# tagged with the room's name; a file per file tested, helpers in support/.
function(room_tests name library)
  add_executable(${name}_tests ${ARGN})
  target_link_libraries(${name}_tests PRIVATE ${library} Catch2::Catch2WithMain)
  target_include_directories(${name}_tests PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name}_tests PRIVATE TOPOVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  TOPOVOL_SHARED_DIR="${TOPOVOL_SHARED_DIR}")
  # A case no spec matches fails (-w NoTests) instead of passing with nothing run.
  catch_discover_tests(${name}_tests EXTRA_ARGS -w NoTests)
endfunction()

room_tests(base topovol_base base/atomic_file_test.cpp base/error_test.cpp base/large_vector_test.cpp base/progress_test.cpp)
room_tests(input topovol_input input/child_process_test.cpp input/dicom_volume_test.cpp input/file_pieces_test.cpp input/nifti_volume_test.cpp input/nrrd_volume_test.cpp
  input/raw_io_test.cpp input/vdb_header_test.cpp input/vdb_volume_test.cpp)
# To write the files it reads, with each format's own library.
target_include_directories(input_tests PRIVATE ${TEEM_INCLUDE_DIR} ${NIFTI2_INCLUDE_DIR} ${GDCM_INCLUDE_DIRS})
target_link_libraries(input_tests PRIVATE OpenVDB::openvdb ${TEEM_LIBRARY} ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY} gdcmMSFF)
room_tests(topology topovol_topology
  topology/interpolant_mesh_test.cpp
  topology/merge_tree_slabs_test.cpp
  topology/extrema_test.cpp
  topology/merge_tree_test.cpp
  topology/persistence_test.cpp
  topology/segment_hierarchy_test.cpp
  topology/simplification_test.cpp
  topology/tree_test.cpp
  topology/vertex_order_test.cpp
)
room_tests(scene topovol_scene scene/scene_edit_test.cpp scene/scene_file_test.cpp scene/transfer_function_test.cpp)
room_tests(grids topovol_grids grids/segment_volume_test.cpp)
room_tests(render topovol_render
  render/analytic_image_test.cpp
  render/brick_bvh_test.cpp
  render/environment_map_test.cpp
  render/lighting_test.cpp
  render/medium_test.cpp
  render/pick_test.cpp
  render/path_tracer_test.cpp
  render/preintegrated_test.cpp
  render/ray_sample_test.cpp
  render/renderer_test.cpp
  render/saddle_boundary_test.cpp
  render/segment_rule_test.cpp
  render/simd_batch_test.cpp
  render/transfer_table_test.cpp
  render/uniform_cells_test.cpp
  render/visible_cells_test.cpp
)
target_link_libraries(render_tests PRIVATE TBB::tbb OpenImageIO::OpenImageIO)  # (to write the maps it reads)
room_tests(ui topovol_ui ui/classification_test.cpp ui/panels_test.cpp ui/script_test.cpp ui/session_test.cpp
           ui/tree_layout_test.cpp ui/plot_axes_test.cpp)
target_link_libraries(ui_tests PRIVATE PkgConfig::IMGUI)  # the panels test draws without a window

set(PYTHON /usr/bin/python3)  # Debian's, which has gudhi, openvdb and numpy (see shared/notes/STACK.md)
set(TEST_DATA "${CMAKE_CURRENT_BINARY_DIR}/data")

add_test(NAME cli COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_cli.py $<TARGET_FILE:topovol>)
if(TARGET topovol_python)
  add_test(NAME python COMMAND ${PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TOPOVOL_CLI=$<TARGET_FILE:topovol>;TOPOVOL_SHARED=${TOPOVOL_SHARED_DIR}")
endif()
add_test(NAME formats COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_formats.py $<TARGET_FILE:topovol>
                               ${TOPOVOL_SHARED_DIR}/data)
add_test(NAME render_cli COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_render_cli.py $<TARGET_FILE:topovol>
                                 ${PROJECT_SOURCE_DIR}/scenes ${TOPOVOL_SHARED_DIR}/data)

add_test(NAME own_data COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_own_data.py $<TARGET_FILE:topovol>
                               ${TOPOVOL_SHARED_DIR}/data)

add_test(NAME input_limits COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_input_limits.py $<TARGET_FILE:topovol>
                                   ${PROJECT_SOURCE_DIR}/scenes ${TOPOVOL_SHARED_DIR}/data)

add_test(NAME disk_faults COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_disk_faults.py $<TARGET_FILE:topovol>
                                  ${PROJECT_SOURCE_DIR}/scenes ${TOPOVOL_SHARED_DIR}/data)

add_test(NAME progress_cli COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_progress_cli.py $<TARGET_FILE:topovol>
                                   ${PROJECT_SOURCE_DIR}/scenes)

# Includes go one way between the rooms (README, "Layout"); headers keep heavy libraries out.
add_test(NAME layers COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_layers.py ${PROJECT_SOURCE_DIR})

# `cmake --install` and the Debian package run the main job without the source tree.
add_test(NAME install_tree COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_install.py ${PROJECT_BINARY_DIR}
                                   ${PROJECT_SOURCE_DIR})

# The VDB export read back by OpenVDB's vdb_print, python3-openvdb and Blender.
add_test(NAME export_vdb COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_export.py $<TARGET_FILE:topovol>
                                 ${PROJECT_SOURCE_DIR})

# The window under Xvfb, driven by a script.
add_test(NAME viewer COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_viewer.py $<TARGET_FILE:topovol>
                             ${PROJECT_SOURCE_DIR} ${TOPOVOL_SHARED_DIR}/data)
# Sanitized, it takes about 1460 s on a quiet 2-core host, near ctest's default 1500 s, and its
# render threads run at nice 10 (ui/render_worker.cpp), so other load slows it most. Each window's
# own limit in check_viewer.py (300 s, 1200 s sanitized) still catches a hang.
if(TOPOVOL_SANITIZERS)
  set_tests_properties(viewer PROPERTIES TIMEOUT 3600)
endif()

# Golden images of the bundled scenes: compared by the tests, rewritten only by `update_golden`.
set(golden_scenes default nucleon neghip tooth tooth_path)
set(golden_args $<TARGET_FILE:topovol> ${PROJECT_SOURCE_DIR}/scenes ${TOPOVOL_SHARED_DIR}/data
                ${CMAKE_CURRENT_SOURCE_DIR}/golden ${CMAKE_CURRENT_BINARY_DIR}/golden_out)
foreach(scene IN LISTS golden_scenes)
  add_test(NAME golden_${scene} COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/golden.py check ${golden_args} ${scene})
endforeach()
add_test(NAME golden_tolerance_tells_images_apart
         COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/golden.py differ
                 ${CMAKE_CURRENT_SOURCE_DIR}/golden/default.png ${CMAKE_CURRENT_SOURCE_DIR}/golden/tooth.png)
add_custom_target(update_golden
  COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/golden.py update ${golden_args} ${golden_scenes}
  DEPENDS topovol
  COMMENT "Rewriting the golden images in tests/golden/")

# Trees and pairs identical to TTK's, for every volume TTK's outputs are given for.
file(GLOB ttk_dirs LIST_DIRECTORIES true "${TOPOVOL_SHARED_DIR}/reference/ttk/*")
foreach(dir IN LISTS ttk_dirs)
  get_filename_component(volume "${dir}" NAME)
  add_test(NAME ttk_${volume}
           COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/compare_ttk.py $<TARGET_FILE:topovol>
                   ${TOPOVOL_SHARED_DIR}/data/${volume}.raw ${dir} ${TEST_DATA})
  set_tests_properties(ttk_${volume} PROPERTIES FIXTURES_REQUIRED test_data)
endforeach()

# Join and split pairs identical to GUDHI's, on every shared volume up to tooth's size and on
# generated volumes with many ties.
add_test(NAME make_test_data COMMAND ${CMAKE_COMMAND} -E make_directory ${TEST_DATA})
set_tests_properties(make_test_data PROPERTIES FIXTURES_SETUP test_data)
set(gudhi_volumes)
file(GLOB shared_volumes "${TOPOVOL_SHARED_DIR}/data/*.raw")
foreach(path IN LISTS shared_volumes)
  file(SIZE "${path}" bytes)
  if(bytes LESS_EQUAL 1558802)
    list(APPEND gudhi_volumes "${path}")
  endif()
endforeach()
foreach(recipe IN ITEMS "noise;2;31,17,13;uint8" "noise;3;40,30,20;uint8" "noise;16;25,25,25;uint16"
                        "gaussians;0;48,40,36;float32")
  list(GET recipe 0 name)
  list(GET recipe 1 levels)
  list(GET recipe 2 dims)
  list(GET recipe 3 type)
  string(REPLACE "," "x" size "${dims}")
  set(path "${TEST_DATA}/${name}${levels}_${size}_${type}.raw")
  add_test(NAME generate_${name}${levels}
           COMMAND topovol generate ${name} --levels ${levels} --dims ${dims} --type ${type} --noise 0.03 -o ${path})
  set_tests_properties(generate_${name}${levels} PROPERTIES FIXTURES_SETUP generated FIXTURES_REQUIRED test_data)
  list(APPEND gudhi_volumes "${path}")
endforeach()
# The trilinear mesh's pairs against GUDHI on 8x and 16x refined samplings of the interpolant.
add_test(NAME gudhi_trilinear COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_trilinear.py
         $<TARGET_FILE:topovol> ${TEST_DATA}/trilinear ${TOPOVOL_SHARED_DIR}/data)
set_tests_properties(gudhi_trilinear PROPERTIES FIXTURES_REQUIRED test_data)
foreach(path IN LISTS gudhi_volumes)
  get_filename_component(volume "${path}" NAME_WE)
  add_test(NAME gudhi_${volume}
           COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/compare_gudhi.py $<TARGET_FILE:topovol> ${path} ${TEST_DATA})
  set_tests_properties(gudhi_${volume} PROPERTIES FIXTURES_REQUIRED "test_data;generated")
endforeach()

# Benchmarks print figures; they are not tests (see README, "Performance").
add_executable(topology_bench bench/topology_bench.cpp)
target_link_libraries(topology_bench PRIVATE topovol_topology)
target_include_directories(topology_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(topology_bench PRIVATE TOPOVOL_SHARED_DIR="${TOPOVOL_SHARED_DIR}")

add_executable(path_bench bench/path_bench.cpp)
target_link_libraries(path_bench PRIVATE topovol_render topovol_output)
target_include_directories(path_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(path_bench PRIVATE TOPOVOL_SHARED_DIR="${TOPOVOL_SHARED_DIR}"
                                              TOPOVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(render_bench bench/render_bench.cpp)
target_link_libraries(render_bench PRIVATE topovol_render topovol_output)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(render_bench PRIVATE TOPOVOL_SHARED_DIR="${TOPOVOL_SHARED_DIR}"
                                                TOPOVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_plot bench/plot_main.cpp bench/plot.cpp)  # apart: OpenImageIO's libraries weigh
target_link_libraries(bench_plot PRIVATE topovol_output topovol_ui OpenImageIO::OpenImageIO)
target_include_directories(bench_plot PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(render_bench bench_plot)
add_dependencies(path_bench bench_plot)

add_test(NAME bench_plot COMMAND ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_plot.py $<TARGET_FILE:render_bench>
         ${CMAKE_CURRENT_BINARY_DIR}/bench_plot_work)

# The set-up's package list covers every file configure and the build read (check_packages.py):
# the files of the imported targets our targets link, and the imported tools (a package's CMake
# config refuses to load without them, as OpenImageIO's does without /usr/bin/iconvert).
set(linked_files "")
set(walked "")
function(walk_links target)
  if(target IN_LIST walked OR NOT TARGET ${target})
    return()
  endif()
  list(APPEND walked ${target})
  set(properties LINK_LIBRARIES INTERFACE_LINK_LIBRARIES INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(imported ${target} IMPORTED)
  if(imported)
    list(APPEND properties IMPORTED_LOCATION)
    get_target_property(configs ${target} IMPORTED_CONFIGURATIONS)
    foreach(config IN LISTS configs)
      list(APPEND properties IMPORTED_LOCATION_${config} IMPORTED_LINK_INTERFACE_LIBRARIES_${config})
    endforeach()
  endif()
  foreach(property IN LISTS properties)
    get_target_property(values ${target} ${property})
    foreach(value IN LISTS values)
      string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" value "${value}")
      if(IS_ABSOLUTE "${value}")
        string(APPEND linked_files "${value}\n")
      elseif(NOT value MATCHES "\\$<" AND TARGET ${value})
        walk_links(${value})
      endif()
    endforeach()
  endforeach()
  set(walked ${walked} PARENT_SCOPE)
  set(linked_files "${linked_files}" PARENT_SCOPE)
endfunction()
foreach(target IN ITEMS topovol topology_tests render_tests topology_bench render_bench)
  walk_links(${target})
endforeach()
foreach(dir IN ITEMS "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/ui" "${CMAKE_CURRENT_SOURCE_DIR}")
  get_property(imported DIRECTORY "${dir}" PROPERTY IMPORTED_TARGETS)
  foreach(target IN LISTS imported)
    get_target_property(type ${target} TYPE)
    if(type STREQUAL "EXECUTABLE")
      walk_links(${target})
    endif()
  endforeach()
endforeach()
file(WRITE "${PROJECT_BINARY_DIR}/imported_files.txt" "${linked_files}")
set(check_packages ${PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_packages.py ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR}/.ci/packages.sh)
add_test(NAME package_coverage COMMAND ${check_packages})
# The check fails, naming the file, when a package configure needs is left out of the list.
# (zlib1g-dev showed it until NIfTI's and Python's -dev packages came to depend on it.)
add_test(NAME package_coverage_without_teem COMMAND ${check_packages} --without libteem-dev)
add_test(NAME package_coverage_without_oiio_tools COMMAND ${check_packages} --without openimageio-tools)
set_tests_properties(package_coverage_without_teem PROPERTIES
                     PASS_REGULAR_EXPRESSION "/usr/lib/libteem\\.so: from libteem-dev, which the set-up does not install")
set_tests_properties(package_coverage_without_oiio_tools PROPERTIES
                     PASS_REGULAR_EXPRESSION "/usr/bin/iconvert: from openimageio-tools, which the set-up does not install")
