add_subdirectory(base)

# The topology library: volumes in, trees, pairs and segmentations out. No rendering here.
add_library(topovol_topology STATIC
  contour_tree.cpp
  generate.cpp
  interpolant_mesh.cpp
  interpolant_saddles.cpp
  merge_tree.cpp
  persistence.cpp
  raw_io.cpp
  segment_hierarchy.cpp
  simplification.cpp
  topology.cpp
  tree.cpp
  tree_types.cpp
  vertex_order.cpp
  volume.cpp
)
target_include_directories(topovol_topology PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_topology PUBLIC topovol_base TBB::tbb)
