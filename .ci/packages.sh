# The Debian 12 packages TopoVol's set-up installs, sourced by setup.sh and read by the
# package-coverage test (tests/tools/check_packages.py): every file that configure and the build
# read under /usr must come from one of these or from what they depend on.
# To configure and build (OpenVDB's FindOpenVDB.cmake needs zlib1g-dev and libboost-iostreams-dev;
# OpenImageIO's CMake config checks that its tools, openimageio-tools, are there; teem, NIfTI and
# GDCM read NRRD, NIfTI and DICOM; pybind11 and Python's headers build the Python module).
build_packages=(cmake ninja-build ccache g++ pkgconf
                libopenvdb-dev libnanovdb-dev libblosc-dev libboost-iostreams-dev zlib1g-dev libtbb-dev
                libembree-dev libhwy-dev libopenimageio-dev openimageio-tools libglfw3-dev libimgui-dev libgl-dev
                catch2 nlohmann-json3-dev libcli11-dev libteem-dev libnifti2-dev libgdcm-dev
                pybind11-dev python3-dev)
# To run the tests: the independent checking tools, a headless X server, cpack's DEB tools,
# clang with its sanitizer and libFuzzer runtimes for the fuzzing (fuzz.sh), the font of the
# render benchmark's plot, and the NRRD, NIfTI and DICOM tools that make the format tests' real
# files.
test_packages=(python3 python3-numpy python3-gudhi python3-openvdb libopenvdb-tools blender
               xvfb xauth libgl1-mesa-dri dpkg-dev file clang-14 libclang-rt-14-dev fonts-dejavu-core
               teem-apps nifti-bin libgdcm-tools python3-pytest)
