// OpenVDB input: float grids become float32 volumes, double grids float64 ones (values beyond
// float's range kept), with the grid's spacing and origin.
#include "topology/input/vdb_volume.h"

#include <catch2/catch.hpp>

#include <openvdb/openvdb.h>

#include <string>
#include <vector>

#include "tests/support/temp_folder.h"

using namespace topovol;

TEST_CASE("a double grid keeps values beyond float's range", "[input]") {
  openvdb::initialize();
  const topovol::test::TempFolder dir("vdb_volume");
  auto grid = openvdb::DoubleGrid::create(0.0);
  grid->setName("density");
  grid->setTransform(openvdb::math::Transform::createLinearTransform(0.5));
  auto acc = grid->getAccessor();
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 2; ++y)
      for (int z = 0; z < 2; ++z) acc.setValue({x + 4, y, z}, (x - 1) * 1e300 + y + 2 * z);
  const std::string path = dir.file("double.vdb");
  openvdb::io::File(path).write({grid});
  const Volume v = readVdbVolume(path, "");
  CHECK(v.type == ScalarType::Float64);
  CHECK(v.dims == Dims{3, 2, 2});
  CHECK(v.spacing[0] == 0.5);
  CHECK(v.origin[0] == 2.0);
  CHECK(v.valueAt(0) == -1e300);
  CHECK(v.valueAt(2) == 1e300);
  CHECK(v.valueAt(1 + 3 * 1 + 6 * 1) == 0 + 1 + 2);
}

// TopoVol's chunk readers (openvdb_chunks.cpp) take the place of OpenVDB's: every compression
// OpenVDB writes reads back the same values, chunks stored compressed (a smooth ramp) and
// uncompressed (noise, which compresses to no less) alike.
TEST_CASE("grids read back under every compression OpenVDB writes", "[input]") {
  openvdb::initialize();
  const topovol::test::TempFolder dir("vdb_chunks");
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  auto acc = grid->getAccessor();
  uint32_t noise = 12345;
  for (int z = 0; z < 20; ++z)
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 40; ++x) {
        noise = noise * 1664525u + 1013904223u;
        acc.setValue({x, y, z}, x < 20 ? float(x + y + z) : float(noise >> 8) / 65536.0f);
      }
  using openvdb::io::COMPRESS_ACTIVE_MASK, openvdb::io::COMPRESS_BLOSC, openvdb::io::COMPRESS_ZIP;
  for (const uint32_t compression : std::vector<uint32_t>{0, COMPRESS_ZIP, COMPRESS_BLOSC, COMPRESS_ZIP | COMPRESS_ACTIVE_MASK,
                                                         COMPRESS_BLOSC | COMPRESS_ACTIVE_MASK}) {
    INFO("compression " << compression);
    const std::string path = dir.file("grid_" + std::to_string(compression) + ".vdb");
    openvdb::io::File file(path);
    file.setCompression(compression);
    file.write({grid});
    file.close();
    const Volume v = readVdbVolume(path, "");
    REQUIRE(v.dims == Dims{40, 20, 20});
    int64_t differing = 0;
    for (int z = 0; z < 20; ++z)
      for (int y = 0; y < 20; ++y)
        for (int x = 0; x < 40; ++x) differing += v.valueAt(x + 40 * (y + 20 * z)) != double(acc.getValue({x, y, z}));
    CHECK(differing == 0);
  }
}

// The dense volume holds every voxel of the active box as the grid gives it: inside tiles (a fill
// over whole leaves), at inactive voxels and over the background, at negative coordinates too.
TEST_CASE("a grid's tiles, inactive voxels and background fill its active box", "[input]") {
  openvdb::initialize();
  const topovol::test::TempFolder dir("vdb_dense");
  auto grid = openvdb::FloatGrid::create(-2.5f);
  grid->setName("density");
  grid->fill(openvdb::CoordBBox({-16, -8, 0}, {15, 7, 7}), 3.0f);  // whole leaves: tiles
  REQUIRE(grid->tree().activeTileCount() > 0);
  auto acc = grid->getAccessor();
  acc.setValue({-21, 9, 10}, 7.0f);  // the box's far corners
  acc.setValue({19, -11, -3}, 8.0f);
  acc.setValueOff({2, 2, -2}, 11.0f);  // inactive, not background
  for (int x = -3; x < 5; ++x) acc.setValue({x, 20 - x, 5}, float(x) * 0.25f);
  const std::string path = dir.file("dense.vdb");
  openvdb::io::File(path).write({grid});
  const Volume v = readVdbVolume(path, "");
  const openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
  REQUIRE(v.dims == Dims{box.dim().x(), box.dim().y(), box.dim().z()});
  int64_t differing = 0, i = 0, background = 0;
  for (int z = box.min().z(); z <= box.max().z(); ++z)
    for (int y = box.min().y(); y <= box.max().y(); ++y)
      for (int x = box.min().x(); x <= box.max().x(); ++x, ++i) {
        differing += v.valueAt(i) != double(acc.getValue({x, y, z}));
        background += v.valueAt(i) == -2.5;
      }
  CHECK(differing == 0);
  CHECK(background > 0);
  CHECK(v.valueAt((2 - box.min().x()) + v.dims[0] * ((2 - box.min().y()) + v.dims[1] * (-2 - box.min().z()))) == 11.0);
}

// Far from the origin: a grid at z = -2e9 and y = 2e9 reads as at the origin (OpenVDB's parallel
// copy overflowed there: a fuzzer's finding), and one within a root node of 2^31 is refused.
TEST_CASE("a grid far from the origin reads, and one at int32's end is refused", "[input]") {
  openvdb::initialize();
  const topovol::test::TempFolder dir("vdb_far");
  auto grid = openvdb::FloatGrid::create(0.0f);
  grid->setName("density");
  auto acc = grid->getAccessor();
  for (int z = 0; z < 20; ++z)
    for (int x = 0; x < 3; ++x) acc.setValue({x + 5, 2000000000 + z % 2, -2000000000 + z}, float(x + 10 * z));
  const std::string path = dir.file("far.vdb");
  openvdb::io::File(path).write({grid});
  const Volume v = readVdbVolume(path, "");
  REQUIRE(v.dims == Dims{3, 2, 20});
  int64_t differing = 0;
  for (int z = 0; z < 20; ++z)
    for (int x = 0; x < 3; ++x) differing += v.valueAt(x + 3 * (z % 2 + 2 * z)) != double(x + 10 * z);
  CHECK(differing == 0);
  acc.setValue({0, 0, 2147483000}, 1.0f);
  openvdb::io::File(dir.file("end.vdb")).write({grid});
  CHECK_THROWS_WITH(readVdbVolume(dir.file("end.vdb"), ""), Catch::Contains("2147483000") && Catch::Contains("beyond"));
}
