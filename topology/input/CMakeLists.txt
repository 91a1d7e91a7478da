# The input room: volumes in. The Volume type, Open SciVis raw files, OpenVDB files and the
# synthetic generators; OpenVDB's headers stay in vdb_volume.cpp (and openvdb_chunks.cpp).
add_library(topovol_input STATIC
  file_pieces.cpp
  generate.cpp
  openvdb_chunks.cpp
  raw_io.cpp
  vdb_header.cpp
  vdb_volume.cpp
  volume.cpp
  volume_file.cpp
)
target_include_directories(topovol_input PUBLIC ${PROJECT_SOURCE_DIR})
find_library(BLOSC_LIBRARY blosc REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(topovol_input PUBLIC topovol_base PRIVATE OpenVDB::openvdb TBB::tbb ${BLOSC_LIBRARY} ZLIB::ZLIB)
# openvdb_chunks.cpp takes the place of OpenVDB 10.0's two chunk readers: every executable that
# links this room pulls them in and exports them, so that the library's calls reach them.
foreach(symbol _ZN7openvdb5v10_02io15bloscFromStreamERSiPcm _ZN7openvdb5v10_02io15unzipFromStreamERSiPcm)
  target_link_options(topovol_input INTERFACE "LINKER:--undefined=${symbol}" "LINKER:--export-dynamic-symbol=${symbol}")
endforeach()
