// The export: value, density and colour grids over the shown voxels, written with OpenVDB.
#include "render/output/vdb_export.h"

#include <filesystem>
#include <optional>

#include <openvdb/tools/Prune.h>
#include <openvdb/tree/LeafManager.h>

#include "render/grids/segment_volume_grids.h"
#include "render/scene/scene.h"
#include "topology/base/base.h"
#include "topology/input/input.h"

namespace topovol {

namespace {

// A grid of `GridT` with the active voxels of `topology`, each set to f(coord), where
// f = makeF() is made once per leaf (so that it can hold accessors of its own).
template <class GridT, class MakeF>
typename GridT::Ptr gridOverShownVoxels(const openvdb::Int32Grid& topology, const std::string& name, MakeF&& makeF) {
  auto grid = GridT::create(typename GridT::ValueType(0));
  grid->setName(name);
  grid->tree().topologyUnion(topology.tree());
  openvdb::tree::LeafManager<typename GridT::TreeType> leaves(grid->tree());
  leaves.foreach ([&](typename GridT::TreeType::LeafNodeType& leaf, size_t) {
    auto f = makeF();
    for (auto v = leaf.beginValueOn(); v; ++v) v.setValue(f(v.getCoord()));
  });
  return grid;
}

// One mask grid (1 at its voxels) per segment with a voxel in `segments`.
openvdb::GridPtrVec segmentMasks(const openvdb::Int32Grid& segments, const std::vector<char>& shown) {
  std::vector<openvdb::FloatGrid::Ptr> masks(shown.size());
  std::vector<openvdb::FloatGrid::Accessor> accessors;
  std::vector<int32_t> accessorOf(shown.size(), -1);
  for (auto v = segments.cbeginValueOn(); v; ++v) {
    const int32_t s = *v;
    if (accessorOf[s] < 0) {
      masks[s] = openvdb::FloatGrid::create(0.0f);
      masks[s]->setName("segment_" + std::to_string(s));
      accessorOf[s] = int32_t(accessors.size());
      accessors.push_back(masks[s]->getAccessor());
    }
    accessors[accessorOf[s]].setValueOn(v.getCoord(), 1.0f);
  }
  openvdb::GridPtrVec out;
  for (auto& m : masks)
    if (m) {
      openvdb::tools::prune(m->tree());
      out.push_back(m);
    }
  return out;
}

// Whether the shown segments' groups take more than one value of a transfer function's `field`.
bool differsAcrossGroups(const Scene& scene, const std::vector<GroupId>& groups, const std::vector<char>& shown,
                         double TransferFunction::*field) {
  std::optional<double> first;
  for (size_t s = 0; s < groups.size(); ++s) {
    if (!shown[s]) continue;
    const double x = groupTransferFunction(scene, groups[s]).*field;
    if (first && *first != x) return true;
    first = x;
  }
  return false;
}

void writeAtomically(const openvdb::GridPtrVec& grids, const openvdb::MetaMap& meta, const std::string& path) {
  TemporaryFile temp(path);
  try {
    openvdb::io::File file(temp.path());
    file.write(grids, meta);
    file.close();
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot write the OpenVDB file (" + e.what() + ")");
  }
  temp.sync();
  // OpenVDB does not report a failed write (a full disk): read back what reached the file.
  std::vector<VdbGridEntry> written;
  try {
    written = checkVdbFile(temp.path());
  } catch (const InputError&) {
  }
  std::error_code ec;
  const auto size = std::filesystem::file_size(temp.path(), ec);
  if (written.size() != grids.size() || ec || int64_t(size) != written.back().end)
    throw InputError(path + ": cannot write the OpenVDB file: what reached the disk is incomplete (is it full?)");
  temp.rename();
}

}  // namespace

std::vector<ExportedGrid> exportVdb(const Scene& scene, const SceneData& data, const std::string& path,
                                    const ExportOptions& options) {
  checkOutputPath(path);
  const openvdb::math::Transform::Ptr transform = worldTransform(data.volume);  // refused before the work
  const size_t segmentCount = data.segmentation.segments.size();
  const std::vector<GroupId> groups = segmentGroups(scene, segmentCount);
  const std::vector<char> shown = shownSegments(scene, segmentCount);
  const SegmentVolume volume(data.volume, data.segmentation, shown, 0);
  const openvdb::FloatGrid& values = *volume.grids().values;
  const openvdb::Int32Grid& segments = *volume.grids().segments;

  // Per leaf: the value and the transfer function of the segment at each voxel.
  auto sampler = [&] {
    return [&, v = values.getConstAccessor(), s = segments.getConstAccessor()](const openvdb::Coord& c) mutable {
      return std::pair{v.getValue(c), &groupTransferFunction(scene, groups[s.getValue(c)])};
    };
  };
  auto value = gridOverShownVoxels<openvdb::FloatGrid>(
      segments, "value", [&] { return [f = sampler()](const openvdb::Coord& c) mutable { return f(c).first; }; });
  auto density = gridOverShownVoxels<openvdb::FloatGrid>(segments, "density", [&] {
    return [f = sampler()](const openvdb::Coord& c) mutable {
      const auto [v, tf] = f(c);
      return evaluate(*tf, v).alpha;
    };
  });
  density->setGridClass(openvdb::GRID_FOG_VOLUME);
  auto color = gridOverShownVoxels<openvdb::Vec3SGrid>(segments, "color", [&] {
    return [f = sampler()](const openvdb::Coord& c) mutable {
      const auto [v, tf] = f(c);
      const Rgba x = evaluate(*tf, v);
      return openvdb::Vec3s(x.rgb[0], x.rgb[1], x.rgb[2]);
    };
  });
  openvdb::tools::prune(value->tree());
  openvdb::tools::prune(density->tree(), 1e-6f);
  // Not tolerance-pruned: OpenVDB's tolerance test on vectors compares them lexicographically, so a
  // leaf whose red is constant would become one colour.
  openvdb::tools::pruneInactive(color->tree());
  openvdb::GridPtrVec grids{value, density, color};
  // Cycles takes one phase function and emission per material: where shown groups scatter or emit
  // differently, the export gives each voxel its group's, for the Blender script's attributes.
  for (auto [name, field] : {std::pair{"g", &TransferFunction::g}, std::pair{"emission", &TransferFunction::emission}}) {
    if (!differsAcrossGroups(scene, groups, shown, field)) continue;
    auto grid = gridOverShownVoxels<openvdb::FloatGrid>(segments, name, [&, field = field] {
      return [f = sampler(), field](const openvdb::Coord& c) mutable { return float(f(c).second->*field); };
    });
    openvdb::tools::prune(grid->tree());
    grids.push_back(grid);
  }
  if (options.perSegment)
    for (auto& mask : segmentMasks(segments, shown)) grids.push_back(mask);
  for (auto& grid : grids) grid->setTransform(transform->copy());

  openvdb::MetaMap meta;
  meta.insertMeta("topovol:tree", openvdb::StringMetadata(std::string(treeTypeName(scene.tree))));
  meta.insertMeta("topovol:threshold", openvdb::DoubleMetadata(data.threshold));
  meta.insertMeta("topovol:persistence", openvdb::DoubleMetadata(scene.persistence));
  meta.insertMeta("topovol:relative", openvdb::BoolMetadata(scene.relative));
  meta.insertMeta("topovol:volume", openvdb::StringMetadata(data.volume.source));
  meta.insertMeta("topovol:transfer_functions",
                  openvdb::StringMetadata(segmentTransferFunctionsJson(scene, groups, shown)));
  meta.insertMeta("topovol:view", openvdb::StringMetadata(viewJson(scene)));
  writeAtomically(grids, meta, path);

  std::vector<ExportedGrid> out;
  for (const auto& g : grids) out.push_back({g->getName(), int64_t(g->activeVoxelCount())});
  return out;
}

}  // namespace topovol
