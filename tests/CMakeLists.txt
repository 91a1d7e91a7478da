# Tests: one Catch2 binary per library, command-line checks, and checks against independent tools.
find_package(Catch2 2 CONFIG REQUIRED)
include(Catch)

add_executable(topology_tests
  topology/persistence_test.cpp
  topology/simplification_test.cpp
  topology/tree_test.cpp
  topology/vertex_order_test.cpp
  topology/volume_io_test.cpp
)
target_link_libraries(topology_tests PRIVATE topovol_topology Catch2::Catch2WithMain)
target_include_directories(topology_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(topology_tests PRIVATE TOPOVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
catch_discover_tests(topology_tests)
