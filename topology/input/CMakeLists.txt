# The input room: volumes in. The Volume type, Open SciVis raw files, OpenVDB files and the
# synthetic generators; OpenVDB's headers stay in vdb_volume.cpp.
add_library(topovol_input STATIC
  generate.cpp
  raw_io.cpp
  vdb_header.cpp
  vdb_volume.cpp
  volume.cpp
  volume_file.cpp
)
target_include_directories(topovol_input PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topovol_input PUBLIC topovol_base PRIVATE OpenVDB::openvdb)
