// The segment volume's grids from per-voxel segment ids, and the marcher's leaves and bricks from
// the grids.
#include "render/grids/segment_volume.h"
#include "render/grids/segment_volume_grids.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/parallel_for.h>

namespace topovol {

using ValueLeaf = openvdb::FloatTree::LeafNodeType;
using SegmentLeaf = openvdb::Int32Tree::LeafNodeType;

namespace {

float storedValue(double v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::clamp(v, -kMax, kMax));
}

int leafOffset(int x, int y, int z) { return (x << 6) | (y << 3) | z; }  // OpenVDB's order in a leaf

struct LeafPair {
  std::unique_ptr<ValueLeaf> values;      // if a shown voxel is within the border of the leaf (or `near`)
  std::unique_ptr<SegmentLeaf> segments;  // if the leaf holds a shown voxel (with `reach`: as `values`)
};

// The leaves at `origin`; `near`: as if a shown voxel were within the border.

LeafPair leavesAt(const Volume& volume, const LargeVector<int32_t>& voxelSegment, const std::vector<char>& shown,
                  int border, bool reach, bool near, const openvdb::Coord& origin) {
  const Dims& d = volume.dims;
  auto index = [&](int64_t x, int64_t y, int64_t z) { return x + d[0] * (y + d[1] * z); };
  for (int64_t z = std::max<int64_t>(0, origin.z() - border);
       !near && z < std::min<int64_t>(d[2], origin.z() + kBrickSide + border); ++z)
    for (int64_t y = std::max<int64_t>(0, origin.y() - border);
         !near && y < std::min<int64_t>(d[1], origin.y() + kBrickSide + border); ++y)
      for (int64_t x = std::max<int64_t>(0, origin.x() - border);
           x < std::min<int64_t>(d[0], origin.x() + kBrickSide + border); ++x)
        if (shown[voxelSegment[index(x, y, z)]]) {
          near = true;
          break;
        }
  LeafPair out;
  if (!near) return out;
  out.values = std::make_unique<ValueLeaf>(origin, 0.0f, false);
  if (reach) out.segments = std::make_unique<SegmentLeaf>(origin, -1, false);
  visitValues(volume, [&](const auto* v) {
    for (int lx = 0; lx < kBrickSide; ++lx)
      for (int ly = 0; ly < kBrickSide; ++ly)
        for (int lz = 0; lz < kBrickSide; ++lz) {
          // Past the volume's far faces (a partial leaf) the outermost voxels repeat, inactive.
          const int64_t x = origin.x() + lx, y = origin.y() + ly, z = origin.z() + lz;
          const float value =
              storedValue(double(v[index(std::min(x, d[0] - 1), std::min(y, d[1] - 1), std::min(z, d[2] - 1))]));
          out.values->setValueOnly(leafOffset(lx, ly, lz), value);
          if (x >= d[0] || y >= d[1] || z >= d[2]) continue;
          const int32_t s = voxelSegment[index(x, y, z)];
          if (!shown[s]) continue;
          out.values->setValueOn(leafOffset(lx, ly, lz));
          if (!out.segments) out.segments = std::make_unique<SegmentLeaf>(origin, -1, false);
          out.segments->setValueOn(leafOffset(lx, ly, lz), s);
        }
  });
  return out;
}

// The values of a leaf and `pool.border` voxels around it, as the value grid stores them; clamped
// coordinates, so that sampling at the volume's faces repeats the outermost voxels.
void fillBlock(const Volume& volume, const BrickPool& pool, const std::array<int32_t, 3>& o, float* block) {
  const Dims& d = volume.dims;
  const int side = pool.blockSide(), border = pool.border;
  visitValues(volume, [&](const auto* v) {
    for (int z = 0; z < side; ++z)
      for (int y = 0; y < side; ++y)
        for (int x = 0; x < side; ++x) {
          const int64_t vx = std::clamp<int64_t>(o[0] + x - border, 0, d[0] - 1);
          const int64_t vy = std::clamp<int64_t>(o[1] + y - border, 0, d[1] - 1);
          const int64_t vz = std::clamp<int64_t>(o[2] + z - border, 0, d[2] - 1);
          *block++ = storedValue(double(v[vx + d[0] * (vy + d[1] * vz)]));
        }
  });
}

// For each voxel of a leaf, the range of the values within one voxel of it (x fastest): every
// sample the voxel owns interpolates only those. Separable: a running min/max per axis.
void neighbourhoodRanges(const float* block, const BrickPool& pool, std::array<float, kLeafVoxels>& lo,
                         std::array<float, kLeafVoxels>& hi) {
  const int side = pool.blockSide(), b = pool.border;
  const int64_t size = pool.blockSize();
  std::vector<float> mn(block, block + size), mx(block, block + size), tmn(size), tmx(size);
  const int64_t stride[3] = {1, side, int64_t(side) * side};
  for (int a = 0; a < 3; ++a) {
    for (int64_t i = 0; i < size; ++i) {
      const int64_t coordinate = i / stride[a] % side;
      float l = mn[i], h = mx[i];
      if (coordinate > 0) l = std::min(l, mn[i - stride[a]]), h = std::max(h, mx[i - stride[a]]);
      if (coordinate + 1 < side) l = std::min(l, mn[i + stride[a]]), h = std::max(h, mx[i + stride[a]]);
      tmn[i] = l;
      tmx[i] = h;
    }
    mn.swap(tmn);
    mx.swap(tmx);
  }
  for (int z = 0; z < kBrickSide; ++z)
    for (int y = 0; y < kBrickSide; ++y)
      for (int x = 0; x < kBrickSide; ++x) {
        const int64_t i = (x + b) + side * ((y + b) + int64_t(side) * (z + b));
        lo[x + kBrickSide * (y + kBrickSide * z)] = mn[i];
        hi[x + kBrickSide * (y + kBrickSide * z)] = mx[i];
      }
}

// The labels of pool leaf `index` (x fastest), from the segment grid's leaf there, and one brick
// per shown segment in it: the box of its voxels' boxes and the range of the values its samples
// can take.
std::vector<Brick> bricksOfLeaf(const SegmentLeaf& leaf, uint32_t index, const BrickPool& pool, const float* block,
                                uint32_t* labels) {
  std::array<float, kLeafVoxels> lo, hi;
  neighbourhoodRanges(block, pool, lo, hi);
  const openvdb::Coord o = leaf.origin();
  std::vector<Brick> bricks;
  for (int z = 0; z < kBrickSide; ++z)
    for (int y = 0; y < kBrickSide; ++y)
      for (int x = 0; x < kBrickSide; ++x) {
        const int32_t s = leaf.getValue(leafOffset(x, y, z));
        *labels++ = s < 0 ? kNoSegment : uint32_t(s);
        if (s < 0) continue;
        const int local = x + kBrickSide * (y + kBrickSide * z);
        const std::array<float, 3> at{float(o.x() + x), float(o.y() + y), float(o.z() + z)};
        auto b = std::find_if(bricks.begin(), bricks.end(), [&](const Brick& k) { return k.segment == uint32_t(s); });
        if (b == bricks.end()) {
          bricks.push_back({index, uint32_t(s), Box3{}, lo[local], hi[local]});
          b = bricks.end() - 1;
        }
        b->box.extend({at[0] - 0.5f, at[1] - 0.5f, at[2] - 0.5f}, {at[0] + 0.5f, at[1] + 0.5f, at[2] + 0.5f});
        b->lo = std::min(b->lo, lo[local]);
        b->hi = std::max(b->hi, hi[local]);
      }
  return bricks;
}

template <class GridT> GridInfo infoOf(const GridT& grid) {
  return {int64_t(grid.tree().activeVoxelCount()), int64_t(grid.tree().leafCount()), int64_t(grid.memUsage())};
}

}  // namespace

SegmentVolume::SegmentVolume(const Volume& volume, const Segmentation& segmentation, const std::vector<char>& shown,
                             int border, bool reach, const std::vector<char>& reachLeaves)
    : impl_(std::make_unique<Impl>()) {
  openvdb::initialize();
  if (segmentation.voxelSegment.size() != static_cast<size_t>(volume.voxelCount()))
    throw std::logic_error("SegmentVolume: the segmentation has no per-voxel ids for this volume");
  if (shown.size() != segmentation.segments.size()) throw std::logic_error("SegmentVolume: one flag per segment");
  const std::array<int64_t, 3> leaves{(volume.dims[0] + 7) / 8, (volume.dims[1] + 7) / 8, (volume.dims[2] + 7) / 8};
  if (!reachLeaves.empty() && reachLeaves.size() != size_t(leaves[0] * leaves[1] * leaves[2]))
    throw std::logic_error("SegmentVolume: one reach flag per region");
  if (isFloatingPoint(volume.type)) {
    constexpr double kMax = std::numeric_limits<float>::max();
    const auto [lo, hi] = valueRange(volume);
    if (lo < -kMax || hi > kMax)
      throw InputError(volume.source + ": values reach " + shortNumber(lo < -kMax ? lo : hi) +
                       ", beyond float's range (3.4e38), which the renderer and the export store; rescale the volume");
  }
  impl_->border = border;
  impl_->dims = volume.dims;
  std::vector<LeafPair> byOrigin(leaves[0] * leaves[1] * leaves[2]);
  tbb::parallel_for(int64_t{0}, int64_t(byOrigin.size()), [&](int64_t c) {
    const openvdb::Coord origin(int(c % leaves[0]) * 8, int(c / leaves[0] % leaves[1]) * 8,
                                int(c / (leaves[0] * leaves[1])) * 8);
    const bool reaching = reach && !reachLeaves.empty() && reachLeaves[size_t(c)];
    byOrigin[c] = leavesAt(volume, segmentation.voxelSegment, shown, border, reach, reaching, origin);
  });
  impl_->values = openvdb::FloatGrid::create(0.0f);
  impl_->values->setName("value");
  impl_->segments = openvdb::Int32Grid::create(-1);
  impl_->segments->setName("segment");
  for (LeafPair& c : byOrigin) {
    if (c.values) impl_->values->tree().addLeaf(c.values.release());
    if (c.segments) impl_->segments->tree().addLeaf(c.segments.release());
  }
}

openvdb::math::Transform::Ptr worldTransform(const Volume& volume) {
  const auto& sp = volume.spacing;
  try {
    auto transform = openvdb::math::Transform::createLinearTransform(1.0);
    transform->preScale(openvdb::Vec3d(sp[0], sp[1], sp[2]));
    transform->postTranslate(openvdb::Vec3d(volume.origin[0], volume.origin[1], volume.origin[2]));
    return transform;
  } catch (const openvdb::ArithmeticError&) {
    throw InputError(volume.source + ": spacing " + shortNumber(sp[0]) + ", " + shortNumber(sp[1]) + ", " +
                     shortNumber(sp[2]) +
                     " is too fine for OpenVDB's transforms (their product must be above 1e-15): give it in larger "
                     "units");
  }
}

SegmentVolume::SegmentVolume(SegmentVolume&&) noexcept = default;
SegmentVolume& SegmentVolume::operator=(SegmentVolume&&) noexcept = default;
SegmentVolume::~SegmentVolume() = default;

const SegmentVolume::Impl& SegmentVolume::grids() const { return *impl_; }

GridInfo SegmentVolume::valueGrid() const { return infoOf(*impl_->values); }
GridInfo SegmentVolume::segmentGrid() const { return infoOf(*impl_->segments); }

BrickPool SegmentVolume::bricks(const Volume& volume) const {
  if (volume.dims != impl_->dims) throw std::logic_error("SegmentVolume::bricks: not the volume it was made from");
  BrickPool pool;
  pool.border = impl_->border;
  pool.dims = impl_->dims;
  std::vector<const SegmentLeaf*> leaves;
  for (auto leaf = impl_->segments->tree().cbeginLeaf(); leaf; ++leaf) leaves.push_back(leaf.getLeaf());
  pool.leafDims = {(pool.dims[0] + 7) / 8, (pool.dims[1] + 7) / 8, (pool.dims[2] + 7) / 8};
  pool.leafIndex.assign(pool.leafDims[0] * pool.leafDims[1] * pool.leafDims[2], -1);
  for (size_t c = 0; c < leaves.size(); ++c) {
    const openvdb::Coord o = leaves[c]->origin();
    pool.leafIndex[o.x() / 8 + pool.leafDims[0] * (o.y() / 8 + pool.leafDims[1] * (o.z() / 8))] = int32_t(c);
  }
  pool.leaves.resize(leaves.size());
  pool.values.resize(leaves.size() * pool.blockSize());
  pool.labels.resize(leaves.size() * kLeafVoxels);
  std::vector<std::vector<Brick>> leafBricks(leaves.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, leaves.size()), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t c = r.begin(); c < r.end(); ++c) {
      const openvdb::Coord o = leaves[c]->origin();
      pool.leaves[c].origin = {o.x(), o.y(), o.z()};
      float* block = pool.values.data() + c * pool.blockSize();
      fillBlock(volume, pool, pool.leaves[c].origin, block);
      leafBricks[c] = bricksOfLeaf(*leaves[c], uint32_t(c), pool, block, pool.labels.data() + c * kLeafVoxels);
    }
  });
  for (auto& bricks : leafBricks) pool.bricks.insert(pool.bricks.end(), bricks.begin(), bricks.end());
  if (std::all_of(pool.values.begin(), pool.values.end(),
                  [](float v) { return v >= 0 && v <= 255 && v == std::floor(v); })) {
    pool.bytes8.assign(pool.values.begin(), pool.values.end());
    pool.bytes8.resize(pool.bytes8.size() + kBlockSlack, 0);
    pool.values = {};
  }
  std::sort(pool.bricks.begin(), pool.bricks.end(), [](const Brick& a, const Brick& b) {
    return a.segment != b.segment ? a.segment < b.segment : a.leaf < b.leaf;
  });
  return pool;
}

}  // namespace topovol
