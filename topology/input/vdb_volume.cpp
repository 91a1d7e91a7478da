// OpenVDB grid to dense volume.
#include "topology/input/vdb_volume.h"

#include <algorithm>
#include <iostream>
#include <limits>
#include <sstream>

#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Dense.h>
#include <tbb/parallel_for.h>

#include "topology/base/base.h"
#include "topology/input/file_pieces.h"
#include "topology/input/raw_io.h"
#include "topology/input/vdb_header.h"

namespace topovol {

namespace {

// Past this many dense voxels per active one a grid is mostly background, which TopoVol would
// store densely (a smoke cloud fills its box; a level set's narrow band fills about 1/100 of it).
constexpr int64_t kMostDensePerActive = 4096, kAlwaysDense = int64_t{1} << 24;

// The active voxels' box as a dense volume of `type` (float32 or float64, as the grid's values).
template <class GridT>
Volume denseCopy(const GridT& grid, ScalarType type, const std::string& path, const WorkAfterLoad& work) {
  const openvdb::CoordBBox box = grid.evalActiveVoxelBoundingBox();
  const int64_t active = int64_t(grid.activeVoxelCount());
  if (box.empty() || active == 0) throw InputError(path + ": grid '" + grid.getName() + "' has no active voxels");
  // OpenVDB's node loops step to the next node's first voxel, past 2^31 - 1 in the last root node.
  constexpr int32_t kMostCoordinate = std::numeric_limits<int32_t>::max() - 4096;
  for (int a = 0; a < 3; ++a)
    if (box.max()[a] > kMostCoordinate || box.min()[a] < -kMostCoordinate)
      throw InputError(path + ": grid '" + grid.getName() + "' has active voxels at coordinate " +
                       std::to_string(box.max()[a] > kMostCoordinate ? box.max()[a] : box.min()[a]) + ", beyond ±" +
                       std::to_string(kMostCoordinate) + " (OpenVDB's node loops overflow there)");
  Dims dims;
  for (int a = 0; a < 3; ++a) dims[a] = int64_t(box.max()[a]) - int64_t(box.min()[a]) + 1;  // int32 would overflow
  checkDims(dims, path + ": grid '" + grid.getName() + "'");
  const int64_t dense = dims[0] * dims[1] * dims[2];
  if (dense > kAlwaysDense && dense / kMostDensePerActive > active)
    throw InputError(path + ": grid '" + grid.getName() + "' has " + std::to_string(active) +
                     " active voxels in a box of " + std::to_string(dense) + " (" + std::to_string(dims[0]) + "x" +
                     std::to_string(dims[1]) + "x" + std::to_string(dims[2]) +
                     "), which TopoVol would store densely; at most " + std::to_string(kMostDensePerActive) +
                     " voxels per active one past 2^24");
  Volume v = makeVolume(dims, type, path, work);
  const openvdb::Vec3d voxel = grid.voxelSize();
  const openvdb::Vec3d origin = grid.indexToWorld(box.min());
  v.spacing = {voxel.x(), voxel.y(), voxel.z()};
  v.origin = {origin.x(), origin.y(), origin.z()};
  // Every voxel of the box, active or not (tiles and background too), x fastest as a Volume is, in
  // slabs of a leaf's depth side by side (OpenVDB's own parallel copy halves the box by (min + max) / 2
  // in int, which overflows past 2^30).
  using Value = typename GridT::ValueType;
  openvdb::tools::Dense<Value, openvdb::tools::LayoutXYZ> values(box, reinterpret_cast<Value*>(v.bytes.data()));
  const int64_t z0 = box.min().z(), firstSlab = z0 >> 3, slabs = (int64_t(box.max().z()) >> 3) - firstSlab + 1;
  tbb::parallel_for(int64_t{0}, slabs, [&](int64_t k) {
    const int64_t lo = std::max(z0, (firstSlab + k) * 8), hi = std::min<int64_t>(box.max().z(), lo | 7);
    openvdb::CoordBBox slab = box;
    slab.min().z() = int32_t(lo), slab.max().z() = int32_t(hi);
    grid.tree().root().copyToDense(slab, values);
  });
  return v;
}

// Runs f with std::cerr silenced: OpenVDB prints its warnings about a corrupt file there ("WARNING:
// multi-buffer trees are no longer supported"); the error TopoVol reports says it in one line.
template <class F> auto withoutCerr(F&& f) {
  std::ostringstream sink;
  struct Restore {
    std::streambuf* saved;
    ~Restore() { std::cerr.rdbuf(saved); }
  } restore{std::cerr.rdbuf(sink.rdbuf())};
  return f();
}

// The file as OpenVDB's stream reader is to see it: the header and file metadata (everything
// before the grid count), the count, and the chosen grid after its instance parent, if any.
std::vector<FilePiece> streamPieces(const std::vector<VdbGridEntry>& entries, const VdbGridEntry& chosen) {
  std::vector<const VdbGridEntry*> grids{&chosen};
  if (!chosen.parent.empty()) {
    const auto parent = std::find_if(entries.begin(), entries.end(), [&](const VdbGridEntry& e) { return e.name == chosen.parent; });
    if (parent != entries.end()) grids.insert(grids.begin(), &*parent);
  }
  const int32_t count = int32_t(grids.size());
  std::vector<FilePiece> pieces{{0, entries.front().descriptor - int64_t(sizeof count), {}},
                                {0, 0, std::string(reinterpret_cast<const char*>(&count), sizeof count)}};
  for (const VdbGridEntry* g : grids) pieces.push_back({g->descriptor, g->end, {}});
  return pieces;
}

}  // namespace

Volume readVdbVolume(const std::string& path, const std::string& gridName, const WorkAfterLoad& work) {
  checkRegularFile(path, "volume file");
  const std::vector<VdbGridEntry> entries = checkVdbFile(path);  // before OpenVDB reads a length from it
  auto scalar = [](const VdbGridEntry& e) {
    return e.type.rfind("Tree_float_5_4_3", 0) == 0 || e.type.rfind("Tree_double_5_4_3", 0) == 0;
  };
  auto named = [&](const std::string& name) {
    return std::find_if(entries.begin(), entries.end(), [&](const VdbGridEntry& e) { return e.name == name; });
  };
  std::string chosen = gridName;
  if (!chosen.empty() && named(chosen) == entries.end())
    throw InputError(path + ": has no grid named '" + shortText(chosen) + "'");
  // TopoVol's own exports keep the raw scalar in `value`, beside density and colour grids.
  if (chosen.empty() && named("value") != entries.end() && scalar(*named("value"))) chosen = "value";
  if (chosen.empty()) {
    const auto first = std::find_if(entries.begin(), entries.end(), scalar);
    if (first == entries.end()) throw InputError(path + ": holds no float or double grid");
    chosen = first->name;
  }
  openvdb::initialize();
  try {
    // OpenVDB reads the header and the chosen grid (with its instance parent) from where
    // checkVdbFile checked them: reading grid after grid, it would take a corrupt grid's wrong end
    // for the next grid's descriptor and allocate for whatever lengths it found there. Our own
    // stream throws at the first read past the pieces: OpenVDB goes on reading zeros from a failed
    // stream, so a corrupt node count would loop for hours.
    FilePiecesBuffer pieces(path, streamPieces(entries, *named(chosen)));
    std::istream in(&pieces);
    in.exceptions(std::ios::failbit | std::ios::badbit);
    const openvdb::GridPtrVecPtr grids = withoutCerr([&] { return openvdb::io::Stream(in, false).getGrids(); });
    openvdb::GridBase::Ptr base;
    for (const auto& g : *grids)
      if (g->getName() == chosen) base = g;
    if (!base) throw InputError(path + ": has no grid named '" + shortText(chosen) + "'");
    Volume v;
    if (auto f = openvdb::gridPtrCast<openvdb::FloatGrid>(base))
      v = denseCopy(*f, ScalarType::Float32, path, work);
    else if (auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base))
      v = denseCopy(*d, ScalarType::Float64, path, work);
    else
      throw InputError(path + ": grid '" + shortText(chosen) + "' is of type " + base->type() +
                       ", not float or double");
    checkFiniteValues(v, path);
    return v;
  } catch (const std::bad_alloc&) {  // a corrupt length inside a grid's compressed data
    throw InputError(path + ": not a readable OpenVDB file (its grid data asks for an absurd allocation)");
  } catch (const std::ios_base::failure&) {
    throw InputError(path + ": not a readable OpenVDB file (its grid data ends early or is corrupt)");
  } catch (const openvdb::Exception& e) {
    throw InputError(path + ": not a readable OpenVDB file (" + std::string(e.what()) + ")");
  }
}

}  // namespace topovol
