add_subdirectory(base)
add_subdirectory(input)

# The topology library: trees, pairs and segmentations of a volume. No rendering here.
add_library(topovol_topology STATIC
  contour_tree.cpp
  extrema.cpp
  interpolant_mesh.cpp
  interpolant_saddles.cpp
  merge_tree.cpp
  merge_tree_slabs.cpp
  overlap.cpp
  persistence.cpp
  segment_hierarchy.cpp
  threshold_choice.cpp
  simplification.cpp
  topology.cpp
  tree.cpp
  tree_types.cpp
  vertex_order.cpp
)
target_include_directories(topovol_topology PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_topology PUBLIC topovol_input topovol_base TBB::tbb)
