# The input room: volumes in. The Volume type, Open SciVis raw files, OpenVDB, NRRD, NIfTI and DICOM
# files and the synthetic generators; each library's headers stay in its one .cpp (OpenVDB's in
# vdb_volume.cpp and openvdb_chunks.cpp, teem's in nrrd_volume.cpp, nifti2_io's in
# nifti_volume.cpp, GDCM's in dicom_volume.cpp).
add_library(topovol_input STATIC
  child_process.cpp
  file_pieces.cpp
  dicom_volume.cpp
  generate.cpp
  nifti_volume.cpp
  nrrd_volume.cpp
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
# Debian 12's TeemConfig.cmake and NIFTIConfig.cmake name files that are not installed (teem's
# build folder, /usr/lib/libznz.so.3.0.0): the libraries and headers are found directly.
find_library(TEEM_LIBRARY teem REQUIRED)
find_path(TEEM_INCLUDE_DIR teem/nrrd.h REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
find_path(NIFTI2_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_package(GDCM CONFIG REQUIRED)
target_include_directories(topovol_input PRIVATE ${TEEM_INCLUDE_DIR} ${NIFTI2_INCLUDE_DIR} ${GDCM_INCLUDE_DIRS})
target_link_libraries(topovol_input PUBLIC topovol_base PRIVATE OpenVDB::openvdb TBB::tbb ${BLOSC_LIBRARY} ZLIB::ZLIB
                      ${TEEM_LIBRARY} ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY} gdcmMSFF)
# openvdb_chunks.cpp takes the place of OpenVDB 10.0's two chunk readers: every executable that
# links this room pulls them in and exports them, so that the library's calls reach them.
foreach(symbol _ZN7openvdb5v10_02io15bloscFromStreamERSiPcm _ZN7openvdb5v10_02io15unzipFromStreamERSiPcm)
  target_link_options(topovol_input INTERFACE "LINKER:--undefined=${symbol}" "LINKER:--export-dynamic-symbol=${symbol}")
endforeach()
