# The base room: what every layer uses and that knows nothing of volumes or rendering: the input
# error, all-or-nothing output files, per-voxel arrays, counter-based hashing, progress and
# cancellation, the 3-vector.
add_library(topovol_base STATIC
  atomic_file.cpp
  error.cpp
  large_vector.cpp
  memory.cpp
  progress.cpp
)
target_include_directories(topovol_base PUBLIC ${PROJECT_SOURCE_DIR})
