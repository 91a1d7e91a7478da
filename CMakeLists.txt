# TopoVol: topology-guided volume exploration on CPUs.
cmake_minimum_required(VERSION 3.25)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

project(TopoVol VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# oneTBB's own config must win over OpenVDB's FindTBB.cmake (see shared/notes/STACK.md).
set(CMAKE_FIND_PACKAGE_PREFER_CONFIG ON)
# Imported targets seen from every folder (tests/CMakeLists.txt lists the files they name).
set(CMAKE_FIND_PACKAGE_TARGETS_GLOBAL ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)
# Every library also goes into the Python module (a shared object): position-independent code,
# without the interposition that would keep the compiler from inlining across a library's functions.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

# -DTOPOVOL_FUZZ=ON with clang++-14: every library instrumented for libFuzzer and the sanitizers of
# TOPOVOL_FUZZ_SANITIZERS, and the harnesses in tests/fuzz/ (.ci/fuzz.sh runs them).
option(TOPOVOL_FUZZ "build the libFuzzer harnesses (clang)" OFF)
set(TOPOVOL_FUZZ_SANITIZERS "address,undefined" CACHE STRING "sanitizers of the fuzz build")
if(TOPOVOL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,${TOPOVOL_FUZZ_SANITIZERS} -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=${TOPOVOL_FUZZ_SANITIZERS})
endif()

# -DTOPOVOL_SANITIZERS=address,undefined: the whole tree and its tests under those sanitizers (GCC;
# .ci/sanitize.sh builds it in build-asan/ and runs the suite there).
set(TOPOVOL_SANITIZERS "" CACHE STRING "sanitizers of the whole build (e.g. address,undefined)")
if(TOPOVOL_SANITIZERS AND NOT TOPOVOL_FUZZ)
  # Invalid bool loads stay recoverable so that tests/tools/ubsan.supp can name OpenVDB's (reading
  # a corrupt file's flag bytes); halt_on_error still stops at any other (.ci/sanitize.sh).
  add_compile_options(-fsanitize=${TOPOVOL_SANITIZERS} -fno-sanitize-recover=all -fsanitize-recover=bool
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${TOPOVOL_SANITIZERS})
endif()

find_package(TBB CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB 10 REQUIRED)
find_package(embree 3.13 CONFIG REQUIRED)
find_package(hwy CONFIG REQUIRED)
find_package(OpenImageIO CONFIG REQUIRED)
# OpenImageIO's target names /usr/include/opencv4, which exists only with libopencv-dev installed
# (see shared/notes/STACK.md): drop it, or CMake's generate step fails.
get_target_property(oiio_includes OpenImageIO::OpenImageIO INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER oiio_includes EXCLUDE REGEX "opencv4")
set_target_properties(OpenImageIO::OpenImageIO PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${oiio_includes}")

add_subdirectory(topology)
add_subdirectory(render)
add_subdirectory(ui)
if(NOT TOPOVOL_FUZZ)
  add_subdirectory(src)
endif()

# `cpack -G DEB` in build/: a Debian package of the installed tree (src/CMakeLists.txt) whose
# dependencies are the runtime libraries the binary links, as dpkg-shlibdeps finds them.
set(CPACK_PACKAGE_NAME topovol)
set(CPACK_PACKAGE_VENDOR "TopoVol")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Topology-guided volume exploration on CPUs")
set(CPACK_PACKAGE_CONTACT "TopoVol developers <topovol@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "blender, python3-openvdb")  # the Blender script reads the view with it
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, python3-numpy")  # the Python module (import topovol)
include(CPack)

include(CTest)
if(TOPOVOL_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(BUILD_TESTING)
  add_subdirectory(tests)
endif()

