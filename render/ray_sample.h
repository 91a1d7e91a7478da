// What the marcher keeps of a ray and reads at a point: the ray's state, its last sample, and the
// interpolated field and exact segment at any point of it (internal to render/ray_marcher.cpp).
#pragma once

#include <array>
#include <cstdint>

#include "render/ray_marcher.h"
#include "render/segment_rule.h"

namespace topovol::march {

// Trilinear interpolation in a brick's block at block coordinates q (all within the block).
// a * (1 - f) + b * f rather than a + f * (b - a): b - a overflows for values near float's limits.
template <class T>
[[gnu::always_inline]] inline float trilinear(const T* block, int side, float qx, float qy, float qz) {
  const int ix = int(qx), iy = int(qy), iz = int(qz);  // q >= 0
  const float fx = qx - float(ix), fy = qy - float(iy), fz = qz - float(iz);
  const T* c = block + ix + side * (iy + side * iz);
  const int dy = side, dz = side * side;
  auto lerp = [](float a, float b, float f) { return a * (1 - f) + b * f; };
  const float x00 = lerp(float(c[0]), float(c[1]), fx), x10 = lerp(float(c[dy]), float(c[dy + 1]), fx);
  const float x01 = lerp(float(c[dz]), float(c[dz + 1]), fx), x11 = lerp(float(c[dz + dy]), float(c[dz + dy + 1]), fx);
  return lerp(lerp(x00, x10, fy), lerp(x01, x11, fy), fz);
}

// The field's gradient at block coordinates q by central differences over one voxel, in world
// units (`spacing` per voxel), with six trilinear reads. In double, as differences of values near
// float's limits overflow. For q > 0 and q < side - 2 (a sample past the volume's faces, whose
// reads truncation keeps within the block).
template <class T>
Vec3 gradientBySixReads(const T* block, int side, const std::array<float, 3>& q, const Vec3& spacing) {
  Vec3 gradient;
  for (int a = 0; a < 3; ++a) {
    std::array<float, 3> up = q, down = q;
    up[a] += 1, down[a] -= 1;
    gradient[a] = (double(trilinear(block, side, up[0], up[1], up[2])) -
                   double(trilinear(block, side, down[0], down[1], down[2]))) /
                  (2 * spacing[a]);
  }
  return gradient;
}

// The same, where q >= 1 and q < side - 2 on each axis (every sample in the volume), from one read
// of 32 voxels: the field at q +- 1 along an axis is interpolated, along it, between the bilinear
// interpolants across it at the four grid planes around q.
template <class T>
[[gnu::always_inline]] inline Vec3 gradientAt(const T* block, int side, const std::array<float, 3>& q,
                                              const Vec3& spacing) {
  const float last = float(side - 2);
  if (!(q[0] >= 1 && q[1] >= 1 && q[2] >= 1 && q[0] < last && q[1] < last && q[2] < last))
    return gradientBySixReads(block, side, q, spacing);
  const int ix = int(q[0]), iy = int(q[1]), iz = int(q[2]);
  const float fx = q[0] - float(ix), fy = q[1] - float(iy), fz = q[2] - float(iz);
  const T* c = block + ix + side * (iy + side * iz);
  const int sy = side, sz = side * side;
  // (Each lambda inlined: left to the inliner, the marcher's growth once made them calls, 25 %
  // of a shaded pass.)
  auto at = [&](int x, int y, int z) __attribute__((always_inline)) { return float(c[x + sy * y + sz * z]); };
  auto lerp = [](float a, float b, float f) __attribute__((always_inline)) { return a * (1 - f) + b * f; };
  auto acrossX = [&](int x) __attribute__((always_inline)) {
    return lerp(lerp(at(x, 0, 0), at(x, 1, 0), fy), lerp(at(x, 0, 1), at(x, 1, 1), fy), fz);
  };
  auto acrossY = [&](int y) __attribute__((always_inline)) {
    return lerp(lerp(at(0, y, 0), at(1, y, 0), fx), lerp(at(0, y, 1), at(1, y, 1), fx), fz);
  };
  auto acrossZ = [&](int z) __attribute__((always_inline)) {
    return lerp(lerp(at(0, 0, z), at(1, 0, z), fx), lerp(at(0, 1, z), at(1, 1, z), fx), fy);
  };
  // (The planes at -1, 0 give the field at q - 1; those at 1, 2 the field at q + 1.)
  auto difference = [&](float m1, float p0, float p1, float p2, float f) __attribute__((always_inline)) {
    return double(lerp(p1, p2, f)) - double(lerp(m1, p0, f));
  };
  return {difference(acrossX(-1), acrossX(0), acrossX(1), acrossX(2), fx) / (2 * spacing[0]),
          difference(acrossY(-1), acrossY(0), acrossY(1), acrossY(2), fy) / (2 * spacing[1]),
          difference(acrossZ(-1), acrossZ(0), acrossZ(1), acrossZ(2), fz) / (2 * spacing[2])};
}

// A sample's segment the marcher has not needed yet (its leaf's voxels all take one table).
constexpr uint32_t kSegmentNotRead = kNoSegment - 1;

// One ray's progress through the volume, a chunk at a time: most rays stop (opaque) long before
// they leave the volume, so the rest of them is never collected.
struct RayState {
  Vec3 org{}, d{};    // index space; t stays the world distance from the eye
  Vec3 halfway{};     // Blinn-Phong's half vector (shading only)
  double offset = 0;  // samples at (k + offset) * step
  double ta = 0, t1 = 0, chunk = 0;
  double t0 = 0;  // where the ray enters the volume
  int64_t k = 0;
  std::array<float, 3> color{0, 0, 0};
  float alpha = 0;
  bool active = false;
  // The previous sample, for splitting a step where it crosses a segment boundary (exact rule).
  struct Sample {
    int64_t k = -2;
    uint32_t table = kNoTable;
    float value = 0;
    std::array<float, 3> q{};  // in its leaf's block
    int32_t leaf = -1;
    uint32_t segment = kSegmentNotRead;  // the exact rule's, once read
    // Field by field: a whole Sample built on the stack and copied in was read back before its
    // parts' stores reached it (a store-forwarding stall each sample).
    void set(int64_t k_, uint32_t table_, float value_, const std::array<float, 3>& q_, int32_t leaf_,
             uint32_t segment_) {
      k = k_, table = table_, value = value_, q = q_, leaf = leaf_, segment = segment_;
    }
  } last;
};

// The point at distance t along the ray.
inline Vec3 pointAt(const RayState& r, double t) {
  return {r.org[0] + t * r.d[0], r.org[1] + t * r.d[1], r.org[2] + t * r.d[2]};
}

// The leaf holding index-space point p (-1: none, also for a point outside the volume, such as a
// skipped sample past its end), the point in its block and the value there, read afresh (the
// marcher keeps them as it goes; this is for points between or before its samples).
struct PointRead {
  int32_t leaf = -1;
  std::array<float, 3> q{};
  float value = 0;
};
// readPoint's leaf and q alone (value left 0), for a caller that may not need the value.
inline PointRead locatePoint(const BrickPool& pool, const Vec3& p) {
  PointRead out;
  // The volume spans [-0.5, dims - 0.5]; a quarter voxel of slack for rounding keeps the block
  // reads in range (border >= 1). NaN fails too.
  for (int a = 0; a < 3; ++a)
    if (!(p[a] >= -0.75 && p[a] <= double(pool.dims[a]) - 0.25)) return out;
  out.leaf = leafOf(pool, nearestVoxel(pool, p));
  if (out.leaf < 0) return out;
  const std::array<int32_t, 3>& o = pool.leaves[out.leaf].origin;
  for (int a = 0; a < 3; ++a) out.q[a] = float(p[a] - double(o[a] - pool.border));
  return out;
}
// The value at a point locatePoint found in a leaf.
template <class T> float pointValue(const BrickPool& pool, const PointRead& at, const T* blocks) {
  return trilinear(blocks + int64_t(at.leaf) * pool.blockSize(), pool.blockSide(), at.q[0], at.q[1], at.q[2]);
}
template <class T> PointRead readPoint(const BrickPool& pool, const Vec3& p, const T* blocks) {
  PointRead out = locatePoint(pool, p);
  if (out.leaf >= 0) out.value = pointValue(pool, out, blocks);
  return out;
}

// The exact rule at a sample (`cache`: see exactSegment), inlined in the marcher's loop.
template <class T>
[[gnu::always_inline]] inline uint32_t exactSegmentAt(const MarchScene& scene, int32_t leaf, const T* blocks,
                                                      const std::array<float, 3>& q, float f, CellRule& cache) {
  const BrickPool& pool = *scene.pool;
  return exactSegment(pool, *scene.hierarchy, scene.uniformCorners->data(), uint32_t(leaf),
                      blocks + int64_t(leaf) * pool.blockSize(), q, f, cache);
}
template <class T> uint32_t exactSegmentAt(const MarchScene& scene, int32_t leaf, const T* blocks,
                                           const std::array<float, 3>& q, float f) {
  CellRule rule;
  return exactSegmentAt(scene, leaf, blocks, q, f, rule);
}

}  // namespace topovol::march
