// Embree user geometry for bricks. The intersect callback records every box the ray crosses and
// leaves the ray's tfar alone, so traversal goes on past it (see shared/notes/STACK.md).
#include "render/brick_bvh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

namespace topovol {

namespace {

// A segment's bricks as Embree's primitives, copied next to each other: the callback reads one
// compact record instead of chasing an index into the pool.
struct BrickBox {
  Box3 hit;  // widened by kBoxMargin
  uint32_t leaf;
};

// The ray interval inside the box, within [enter, leave] (empty: enter >= leave).
void slab(const Box3& box, const std::array<float, 3>& org, const std::array<float, 3>& inverseDir, float& enter,
          float& leave) {
  for (int a = 0; a < 3; ++a) {
    float t0 = (box.lo[a] - org[a]) * inverseDir[a];
    float t1 = (box.hi[a] - org[a]) * inverseDir[a];
    if (t0 > t1) std::swap(t0, t1);
    if (!(t0 <= t1)) t0 = -INFINITY, t1 = INFINITY;  // a zero direction component inside the slab: 0 * inf
    enter = std::max(enter, t0);
    leave = std::min(leave, t1);
  }
}
struct SegmentGeometry {
  std::vector<BrickBox> boxes;  // by primitive id
};

// The intersect context Embree hands back to the callback (the base must come first).
struct CollectContext {
  RTCIntersectContext base;
  const RayPacket* packet;
  std::array<std::array<float, 3>, kPacketSize> inverseDir;
  const Box3* leafSpans;  // widened by kBoxMargin
  RayHits* hits;          // one per lane
};

void brickBounds(const RTCBoundsFunctionArguments* args) {
  const auto* g = static_cast<const SegmentGeometry*>(args->geometryUserPtr);
  const BrickBox& b = g->boxes[args->primID];
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.hit.lo[0], out->lower_y = b.hit.lo[1], out->lower_z = b.hit.lo[2];
  out->upper_x = b.hit.hi[0], out->upper_y = b.hit.hi[1], out->upper_z = b.hit.hi[2];
}

void recordBrick(const RTCIntersectFunctionNArguments* args) {
  const auto* g = static_cast<const SegmentGeometry*>(args->geometryUserPtr);
  auto* context = reinterpret_cast<CollectContext*>(args->context);
  const BrickBox& b = g->boxes[args->primID];
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    // The lane travels in the ray id: Embree may trace a packet's rays one by one.
    const unsigned lane = RTCRayN_id(ray, args->N, i);
    RayHits& hits = context->hits[lane];
    // A leaf of a noisy field holds dozens of bricks: the first one a ray crosses records the
    // leaf's span (the marcher finds each sample's segment itself), the others cost a lookup.
    if (hits.contains(b.leaf)) continue;
    const std::array<float, 3>& org = context->packet->org[lane];
    const std::array<float, 3>& inverseDir = context->inverseDir[lane];
    const float tnear = RTCRayN_tnear(ray, args->N, i), tfar = RTCRayN_tfar(ray, args->N, i);
    float enter = tnear, leave = tfar;
    slab(b.hit, org, inverseDir, enter, leave);
    if (!(enter < leave)) continue;
    enter = tnear, leave = tfar;
    slab(context->leafSpans[b.leaf], org, inverseDir, enter, leave);
    hits.add(b.leaf, enter, leave);
  }
}

}  // namespace

struct BrickBvh::Impl {
  // A brick traversed only while a cover of it is hidden (BrickBounds::cover).
  struct Covered {
    uint32_t segment;
    BrickBox box;
    uint32_t coverFrom, coverTo;  // its covers' segments: coverSegments[coverFrom .. coverTo)
  };

  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  uint32_t segmentCount = 0;
  // By geometry id: segment s's bricks at s, its covered bricks with a hidden cover at
  // segmentCount + s.
  std::vector<SegmentGeometry> geometries;
  std::vector<char> enabled;            // by geometry id
  std::vector<char> hasBricks;          // by segment id
  std::vector<Covered> covered;         // grouped by segment
  std::vector<uint32_t> coverSegments;  // see Covered
  std::vector<char> coveredOn;          // by covered brick: in its segment's geometry
  std::vector<Box3> leafSpans;          // by leaf, widened by kBoxMargin

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(e) + ")");
  }
  void attach(uint32_t id) {
    SegmentGeometry& g = geometries[id];
    RTCGeometry geometry = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(geometry, unsigned(g.boxes.size()));
    rtcSetGeometryUserData(geometry, &g);
    rtcSetGeometryBoundsFunction(geometry, brickBounds, nullptr);
    rtcSetGeometryIntersectFunction(geometry, recordBrick);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene, geometry, id);
    rtcReleaseGeometry(geometry);
    enabled[id] = 1;
  }
  // Whether geometry `id` changed.
  bool enable(uint32_t id, bool on) {
    if (bool(enabled[id]) == on) return false;
    RTCGeometry geometry = rtcGetGeometry(scene, id);
    on ? rtcEnableGeometry(geometry) : rtcDisableGeometry(geometry);
    enabled[id] = on;
    return true;
  }
  // Sets the geometries for `visible` (see setVisible); whether any changed.
  bool show(const std::vector<char>& visible);
};

bool BrickBvh::Impl::show(const std::vector<char>& visible) {
  const auto shown = [&](uint32_t s) { return s < visible.size() && visible[s]; };
  bool changed = false;
  for (uint32_t s = 0; s < segmentCount; ++s) changed |= enable(s, hasBricks[s] && shown(s));
  for (size_t first = 0, end = 0; first < covered.size(); first = end) {
    const uint32_t s = covered[first].segment;
    bool moved = false;
    for (end = first; end < covered.size() && covered[end].segment == s; ++end) {
      const Covered& c = covered[end];
      const char on =
          shown(s) && !std::all_of(coverSegments.begin() + c.coverFrom, coverSegments.begin() + c.coverTo, shown);
      moved |= on != coveredOn[end];
      coveredOn[end] = on;
    }
    if (!moved) continue;
    const uint32_t id = segmentCount + s;
    std::vector<BrickBox> boxes;
    for (size_t i = first; i < end; ++i)
      if (coveredOn[i]) boxes.push_back(covered[i].box);
    const bool any = !boxes.empty();
    if (any) {  // (a disabled geometry keeps its last boxes)
      geometries[id].boxes = std::move(boxes);
      RTCGeometry geometry = rtcGetGeometry(scene, id);
      rtcSetGeometryUserPrimitiveCount(geometry, unsigned(geometries[id].boxes.size()));
      rtcCommitGeometry(geometry);
      changed = true;
    }
    changed |= enable(id, any);
  }
  return changed;
}

BrickBvh::BrickBvh(const BrickPool& pool, const BrickBounds& bounds) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree: no device");
  m.scene = rtcNewScene(m.device);
  // Embree's fast (non-robust) traversal: its box tests may err by a few float ulps of the
  // coordinates (1e-5 voxels here), far below the bricks' margin (kBoxMargin); robust mode is slower.
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  m.segmentCount = pool.bricks.empty() ? 0 : pool.bricks.back().segment + 1;
  m.geometries.resize(2 * size_t{m.segmentCount});
  m.enabled.assign(m.geometries.size(), 0);
  m.hasBricks.assign(m.segmentCount, 0);
  for (uint32_t i = 0; i < pool.bricks.size(); ++i) {
    if (bounds.hit[i].empty()) continue;
    const Brick& brick = pool.bricks[i];
    const BrickBox box{bounds.hit[i].widened(kBoxMargin), brick.leaf};
    const uint32_t from = bounds.coverStart.empty() ? 0 : bounds.coverStart[i];
    const uint32_t to = bounds.coverStart.empty() ? 0 : bounds.coverStart[i + 1];
    if (from == to) {
      m.geometries[brick.segment].boxes.push_back(box);
      continue;
    }
    m.covered.push_back({brick.segment, box, uint32_t(m.coverSegments.size()), 0});
    for (uint32_t k = from; k < to; ++k) m.coverSegments.push_back(pool.bricks[bounds.cover[k]].segment);
    m.covered.back().coverTo = uint32_t(m.coverSegments.size());
    m.geometries[m.segmentCount + brick.segment].boxes.push_back(box);  // all at first, then show() picks
  }
  m.coveredOn.assign(m.covered.size(), 1);
  for (const Box3& span : bounds.leafSpan) m.leafSpans.push_back(span.widened(kBoxMargin));
  for (uint32_t id = 0; id < m.geometries.size(); ++id)
    if (!m.geometries[id].boxes.empty()) m.attach(id);
  for (uint32_t s = 0; s < m.segmentCount; ++s) m.hasBricks[s] = m.enabled[s];
  m.show(std::vector<char>(m.segmentCount, 1));
  rtcCommitScene(m.scene);
  m.check("building the brick hierarchy");
}

BrickBvh::BrickBvh(BrickBvh&&) noexcept = default;
BrickBvh& BrickBvh::operator=(BrickBvh&&) noexcept = default;
BrickBvh::~BrickBvh() = default;

void BrickBvh::setVisible(const std::vector<char>& visible) {
  if (impl_->show(visible)) rtcCommitScene(impl_->scene);
  impl_->check("switching segments");
}

void BrickBvh::collect(const RayPacket& packet, RayHits* hits) const {
  CollectContext context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // neighbouring pixels
  context.packet = &packet;
  context.leafSpans = impl_->leafSpans.data();
  context.hits = hits;
  alignas(32) RTCRayHit8 rays{};
  alignas(32) int valid[kPacketSize];
  for (int i = 0; i < kPacketSize; ++i) {
    valid[i] = packet.active[i] ? -1 : 0;
    if (!packet.active[i]) continue;
    hits[i].clear();
    for (int a = 0; a < 3; ++a) context.inverseDir[i][a] = 1.0f / packet.dir[i][a];
    rays.ray.org_x[i] = packet.org[i][0], rays.ray.org_y[i] = packet.org[i][1], rays.ray.org_z[i] = packet.org[i][2];
    rays.ray.dir_x[i] = packet.dir[i][0], rays.ray.dir_y[i] = packet.dir[i][1], rays.ray.dir_z[i] = packet.dir[i][2];
    rays.ray.tnear[i] = packet.tnear[i];
    rays.ray.tfar[i] = packet.tfar[i];
    rays.ray.mask[i] = ~0u;
    rays.ray.id[i] = unsigned(i);
    rays.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect8(valid, impl_->scene, &context.base, &rays);
}

void spansOf(std::vector<LeafHit>& hits, std::vector<std::array<double, 2>>& spans) {
  spans.clear();
  std::sort(hits.begin(), hits.end(), [](const LeafHit& a, const LeafHit& b) {
    return a.enter != b.enter ? a.enter < b.enter : a.leaf < b.leaf;
  });
  for (const LeafHit& h : hits)
    if (!spans.empty() && h.enter <= spans.back()[1])
      spans.back()[1] = std::max(spans.back()[1], double(h.exit));
    else
      spans.push_back({h.enter, h.exit});
}

void RayHits::add(uint32_t leaf, float enter, float exit) {
  if (const LeafHit* found = find(leaf)) {
    LeafHit& c = leaves[size_t(found - leaves.data())];
    c.enter = std::min(c.enter, enter);
    c.exit = std::max(c.exit, exit);
    return;
  }
  const unsigned h = leaf % kSlots;
  if (!(seen_ >> h & 1) || leaves.size() <= UINT8_MAX) slot_[h] = uint8_t(std::min<size_t>(leaves.size(), UINT8_MAX));
  seen_ |= uint64_t{1} << h;
  leaves.push_back({enter, exit, leaf});
}

}  // namespace topovol
