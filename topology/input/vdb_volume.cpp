// OpenVDB grid to dense volume.
#include "topology/input/vdb_volume.h"

#include <filesystem>

#include <openvdb/openvdb.h>

#include "topology/input/raw_io.h"

namespace topovol {

namespace {

template <class GridT> Volume denseCopy(const GridT& grid, const std::string& path) {
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  if (box.empty()) throw InputError(path + ": grid '" + grid.getName() + "' has no active voxels");
  const openvdb::Coord extent = box.dim();
  Volume v = makeVolume({extent.x(), extent.y(), extent.z()}, ScalarType::Float32, path);
  const openvdb::Vec3d voxel = grid.voxelSize();
  const openvdb::Vec3d origin = grid.indexToWorld(box.min());
  v.spacing = {voxel.x(), voxel.y(), voxel.z()};
  v.origin = {origin.x(), origin.y(), origin.z()};
  auto accessor = grid.getConstAccessor();
  float* out = v.data<float>();
  int64_t i = 0;
  for (int z = box.min().z(); z <= box.max().z(); ++z)
    for (int y = box.min().y(); y <= box.max().y(); ++y)
      for (int x = box.min().x(); x <= box.max().x(); ++x) out[i++] = static_cast<float>(accessor.getValue({x, y, z}));
  return v;
}

}  // namespace

Volume readVdbVolume(const std::string& path, const std::string& gridName) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": no such file");
  openvdb::initialize();
  try {
    openvdb::io::File file(path);
    file.open(false);
    std::string chosen = gridName;
    // TopoVol's own exports keep the raw scalar in `value`, beside density and colour grids.
    if (chosen.empty() && file.hasGrid("value") && file.readGridMetadata("value")->isType<openvdb::FloatGrid>())
      chosen = "value";
    if (chosen.empty()) {
      for (auto it = file.beginName(); it != file.endName(); ++it) {
        const auto meta = file.readGridMetadata(it.gridName());
        if (meta->isType<openvdb::FloatGrid>() || meta->isType<openvdb::DoubleGrid>()) {
          chosen = it.gridName();
          break;
        }
      }
      if (chosen.empty()) throw InputError(path + ": holds no float or double grid");
    } else if (!file.hasGrid(chosen)) {
      throw InputError(path + ": has no grid named '" + chosen + "'");
    }
    const openvdb::GridBase::Ptr base = file.readGrid(chosen);
    file.close();
    Volume v;
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base))
      v = denseCopy(*f, path);
    else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base))
      v = denseCopy(*d, path);
    else
      throw InputError(path + ": grid '" + chosen + "' is of type " + base->type() + ", not float or double");
    checkFiniteValues(v, path);
    return v;
  } catch (const openvdb::Exception& e) {
    throw InputError(path + ": not a readable OpenVDB file (" + std::string(e.what()) + ")");
  }
}

}  // namespace topovol
