// Embree user geometry for leaves. The intersect callback records every leaf the ray crosses and
// leaves the ray's tfar alone, so traversal goes on past it (see shared/notes/STACK.md).
#include "render/brick_bvh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <embree3/rtcore.h>

namespace topovol {

namespace {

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

// A leaf as Embree's primitive: the bound of its shown bricks' hit boxes, which are
// BrickBvh::Impl::shownBoxes[first .. first + count).
struct LeafPrimitive {
  Box3 bound;
  uint32_t leaf, first, count;
};

// A brick with a hit box, as the leaf's primitive is remade from it.
struct BrickBox {
  Box3 hit;  // widened by kBoxMargin
  uint32_t segment;
  uint32_t coverFrom, coverTo;  // its covers' segments: Impl::coverSegments[coverFrom .. coverTo)
};

// The intersect context Embree hands back to the callback (the base must come first).
struct CollectContext {
  RTCIntersectContext base;
  const RayPacket* packet;
  std::array<std::array<float, 3>, kPacketSize> inverseDir;
  RayHits* hits;  // one per lane
};

}  // namespace

struct BrickBvh::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  RTCGeometry geometry = nullptr;  // the leaves, attached to `scene`
  std::vector<BrickBox> bricks;         // with hit boxes, grouped by leaf, the largest box first
  std::vector<uint32_t> leafStart;      // leaf c's: bricks[leafStart[c] .. leafStart[c + 1])
  std::vector<uint32_t> coverSegments;  // see BrickBox
  std::vector<Box3> leafSpans;          // by leaf, widened by kBoxMargin
  std::vector<char> on;                 // by brick: its box is in its leaf's primitive
  // What Embree traverses: the leaves with shown bricks.
  std::vector<LeafPrimitive> primitives;
  std::vector<Box3> shownBoxes;  // see LeafPrimitive

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
  void check(const char* what) const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(std::string("Embree: ") + what + " failed (error " + std::to_string(e) + ")");
  }
  // Remakes the primitives for `visible` (see setVisible); whether any brick changed.
  bool show(const std::vector<char>& visible);
};

namespace {

void leafBounds(const RTCBoundsFunctionArguments* args) {
  const auto* m = static_cast<const BrickBvh::Impl*>(args->geometryUserPtr);
  const Box3& b = m->primitives[args->primID].bound;
  RTCBounds* out = args->bounds_o;
  out->lower_x = b.lo[0], out->lower_y = b.lo[1], out->lower_z = b.lo[2];
  out->upper_x = b.hi[0], out->upper_y = b.hi[1], out->upper_z = b.hi[2];
}

void recordLeaf(const RTCIntersectFunctionNArguments* args) {
  const auto* m = static_cast<const BrickBvh::Impl*>(args->geometryUserPtr);
  auto* context = reinterpret_cast<CollectContext*>(args->context);
  const LeafPrimitive& p = m->primitives[args->primID];
  const Box3* boxes = m->shownBoxes.data() + p.first;
  RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
  for (unsigned i = 0; i < args->N; ++i) {
    if (!args->valid[i]) continue;
    // The lane travels in the ray id: Embree may trace a packet's rays one by one.
    const unsigned lane = RTCRayN_id(ray, args->N, i);
    const std::array<float, 3>& org = context->packet->org[lane];
    const std::array<float, 3>& inverseDir = context->inverseDir[lane];
    const float tnear = RTCRayN_tnear(ray, args->N, i), tfar = RTCRayN_tfar(ray, args->N, i);
    // The leaf counts if the ray crosses one of its shown bricks; then the marcher samples its
    // whole span (finding each sample's segment itself).
    bool crossed = false;
    for (uint32_t k = 0; k < p.count && !crossed; ++k) {
      float enter = tnear, leave = tfar;
      slab(boxes[k], org, inverseDir, enter, leave);
      crossed = enter < leave;
    }
    if (!crossed) continue;
    float enter = tnear, leave = tfar;
    slab(m->leafSpans[p.leaf], org, inverseDir, enter, leave);
    context->hits[lane].add(p.leaf, enter, leave);
  }
}

}  // namespace

bool BrickBvh::Impl::show(const std::vector<char>& visible) {
  const auto shown = [&](uint32_t s) { return s < visible.size() && visible[s]; };
  bool changed = false;
  for (size_t b = 0; b < bricks.size(); ++b) {
    const BrickBox& brick = bricks[b];
    const char now = shown(brick.segment) && (brick.coverFrom == brick.coverTo ||
                                              !std::all_of(coverSegments.begin() + brick.coverFrom,
                                                           coverSegments.begin() + brick.coverTo, shown));
    changed |= now != on[b];
    on[b] = now;
  }
  if (!changed) return false;
  primitives.clear();
  shownBoxes.clear();
  for (uint32_t c = 0; c + 1 < leafStart.size(); ++c) {
    LeafPrimitive p{Box3{}, c, uint32_t(shownBoxes.size()), 0};
    for (uint32_t b = leafStart[c]; b < leafStart[c + 1]; ++b)
      if (on[b]) shownBoxes.push_back(bricks[b].hit), p.bound.extend(bricks[b].hit.lo, bricks[b].hit.hi), ++p.count;
    if (p.count) primitives.push_back(p);
  }
  rtcSetGeometryUserPrimitiveCount(geometry, unsigned(primitives.size()));
  rtcCommitGeometry(geometry);
  primitives.empty() ? rtcDisableGeometry(geometry) : rtcEnableGeometry(geometry);
  return true;
}

BrickBvh::BrickBvh(const BrickPool& pool, const BrickBounds& bounds) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.device = rtcNewDevice(nullptr);
  if (!m.device) throw std::runtime_error("Embree: no device");
  m.scene = rtcNewScene(m.device);
  // Embree's fast (non-robust) traversal: its box tests may err by a few float ulps of the
  // coordinates (1e-5 voxels here), far below the bricks' margin (kBoxMargin); robust mode is slower.
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  uint32_t segmentCount = 0;
  for (const Brick& brick : pool.bricks) segmentCount = std::max(segmentCount, brick.segment + 1);
  // The pool's bricks with hit boxes, grouped by leaf (the pool keeps them by segment).
  std::vector<uint32_t> order;
  for (uint32_t i = 0; i < pool.bricks.size(); ++i)
    if (!bounds.hit[i].empty()) order.push_back(i);
  const auto volume = [&](uint32_t i) {
    const Box3& b = bounds.hit[i];
    return double(b.hi[0] - b.lo[0]) * double(b.hi[1] - b.lo[1]) * double(b.hi[2] - b.lo[2]);
  };
  // The largest box first: the one a ray crossing the leaf most likely crosses.
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return pool.bricks[a].leaf != pool.bricks[b].leaf ? pool.bricks[a].leaf < pool.bricks[b].leaf
                                                      : volume(a) > volume(b);
  });
  m.leafStart.assign(pool.leaves.size() + 1, 0);
  for (const uint32_t i : order) {
    const Brick& brick = pool.bricks[i];
    const uint32_t from = bounds.coverStart.empty() ? 0 : bounds.coverStart[i];
    const uint32_t to = bounds.coverStart.empty() ? 0 : bounds.coverStart[i + 1];
    const uint32_t coverFrom = uint32_t(m.coverSegments.size());
    for (uint32_t k = from; k < to; ++k) m.coverSegments.push_back(pool.bricks[bounds.cover[k]].segment);
    m.bricks.push_back({bounds.hit[i].widened(kBoxMargin), brick.segment, coverFrom, uint32_t(m.coverSegments.size())});
    ++m.leafStart[brick.leaf + 1];
  }
  for (size_t c = 0; c < pool.leaves.size(); ++c) m.leafStart[c + 1] += m.leafStart[c];
  for (const Box3& span : bounds.leafSpan) m.leafSpans.push_back(span.widened(kBoxMargin));
  m.on.assign(m.bricks.size(), 0);
  m.geometry = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserData(m.geometry, &m);
  rtcSetGeometryBoundsFunction(m.geometry, leafBounds, nullptr);
  rtcSetGeometryIntersectFunction(m.geometry, recordLeaf);
  rtcSetGeometryUserPrimitiveCount(m.geometry, 0);
  rtcCommitGeometry(m.geometry);
  rtcAttachGeometry(m.scene, m.geometry);
  rtcReleaseGeometry(m.geometry);  // the scene holds it
  rtcDisableGeometry(m.geometry);  // until show() gives it primitives
  m.show(std::vector<char>(segmentCount, 1));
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
