# The render rooms, from the scene to the image: scene/ (what is shown, how), grids/ (segment
# grids), this folder (the renderer: Embree bricks, the marcher, progressive passes; public face
# renderer.h) and output/ (image and VDB files).
add_subdirectory(scene)
add_subdirectory(grids)

add_library(topovol_render STATIC
  brick_bounds.cpp
  brick_bvh.cpp
  environment_map.cpp
  image.cpp
  image_read.cpp
  medium.cpp
  path_scene.cpp
  path_tracer.cpp
  ray_marcher.cpp
  renderer.cpp
  sample_batch.cpp
  segment_rule.cpp
  transfer_table.cpp
  visible_cells.cpp
)
target_include_directories(topovol_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_render PUBLIC topovol_scene topovol_grids PRIVATE embree TBB::tbb hwy::hwy OpenImageIO::OpenImageIO)
# No fused multiply-adds anywhere in the renderer: the SIMD sample batches (sample_batch.cpp, one
# copy per instruction set) give the per-sample loop's bits only if neither is contracted.
target_compile_options(topovol_render PRIVATE -ffp-contract=off)

add_subdirectory(output)
