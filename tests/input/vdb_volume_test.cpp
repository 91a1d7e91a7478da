// OpenVDB input: float grids become float32 volumes, double grids float64 ones (values beyond
// float's range kept), with the grid's spacing and origin.
#include "topology/input/vdb_volume.h"

#include <catch2/catch.hpp>

#include <openvdb/openvdb.h>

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
