#include "render/ray_marcher.h"

#include <algorithm>
#include <cmath>

#include "render/segment_rule.h"

namespace topovol {

namespace {

// Trilinear interpolation in a brick's block at block coordinates q (all within the block).
// a * (1 - f) + b * f rather than a + f * (b - a): b - a overflows for values near float's limits.
[[gnu::always_inline]] inline float trilinear(const float* block, int side, double qx, double qy, double qz) {
  const int ix = int(qx), iy = int(qy), iz = int(qz);  // q >= 0
  const float fx = float(qx - ix), fy = float(qy - iy), fz = float(qz - iz);
  const float* c = block + ix + side * (iy + side * iz);
  const int dy = side, dz = side * side;
  auto lerp = [](float a, float b, float f) { return a * (1 - f) + b * f; };
  const float x00 = lerp(c[0], c[1], fx), x10 = lerp(c[dy], c[dy + 1], fx);
  const float x01 = lerp(c[dz], c[dz + 1], fx), x11 = lerp(c[dz + dy], c[dz + dy + 1], fx);
  return lerp(lerp(x00, x10, fy), lerp(x01, x11, fy), fz);
}

// The slab intersection of a ray with the volume's index-space box [-0.5, dims - 0.5].
bool clipToVolume(const Vec3& org, const Vec3& dir, const std::array<int64_t, 3>& dims, double& t0, double& t1) {
  t0 = 0;
  t1 = INFINITY;
  for (int a = 0; a < 3; ++a) {
    const double lo = -0.5, hi = double(dims[a]) - 0.5;
    if (dir[a] == 0) {
      if (org[a] < lo || org[a] > hi) return false;
      continue;
    }
    double ta = (lo - org[a]) / dir[a], tb = (hi - org[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 < t1;
}

// Blinn-Phong with a two-sided normal: isosurfaces in a volume have no outside.
std::array<float, 3> shade(const std::array<float, 3>& color, const Vec3& gradient, const Vec3& halfway,
                           const MarchSettings& s) {
  const double length = std::sqrt(gradient[0] * gradient[0] + gradient[1] * gradient[1] + gradient[2] * gradient[2]);
  if (!(length > 0) || !std::isfinite(length)) return color;  // flat: no normal to shade with
  const Vec3& l = s.towardsLight;
  const double nl = std::abs(gradient[0] * l[0] + gradient[1] * l[1] + gradient[2] * l[2]) / length;
  const double nh = std::abs(gradient[0] * halfway[0] + gradient[1] * halfway[1] + gradient[2] * halfway[2]) / length;
  const float diffuse = s.ambient + s.diffuse * float(nl);
  const float specular = s.specular > 0 ? s.specular * std::pow(float(nh), s.shininess) : 0.0f;
  return {color[0] * diffuse + specular, color[1] * diffuse + specular, color[2] * diffuse + specular};
}

}  // namespace

std::array<float, 3> marchRay(const MarchScene& scene, const Vec3& eye, const Vec3& dir, double offset,
                              MarchScratch& scratch) {
  const BrickPool& pool = *scene.pool;
  const MarchSettings& s = scene.settings;
  Vec3 org, d;  // index space; t stays the world distance from the eye
  for (int a = 0; a < 3; ++a) {
    org[a] = (eye[a] - scene.origin[a]) / scene.spacing[a];
    d[a] = dir[a] / scene.spacing[a];
  }
  std::array<float, 3> color{0, 0, 0};
  float alpha = 0;
  double t0, t1;
  if (clipToVolume(org, d, pool.dims, t0, t1)) {
    scene.bvh->collect({float(org[0]), float(org[1]), float(org[2])}, {float(d[0]), float(d[1]), float(d[2])},
                       float(t0), float(t1), scratch.hits);
    std::vector<CellHit>& hits = scratch.hits.cells;
    scratch.cells += int64_t(hits.size());
    std::sort(hits.begin(), hits.end(), [](const CellHit& a, const CellHit& b) {
      return a.enter != b.enter ? a.enter < b.enter : a.cell < b.cell;
    });
    Vec3 halfway{0, 0, 0};
    if (s.shading) {
      Vec3 h{s.towardsLight[0] - dir[0], s.towardsLight[1] - dir[1], s.towardsLight[2] - dir[2]};
      const double n = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      halfway = n > 0 ? Vec3{h[0] / n, h[1] / n, h[2] / n} : s.towardsLight;
    }
    const int side = pool.blockSide();
    std::vector<uint32_t>& open = scratch.open;  // indices into hits of the cells holding t
    std::vector<uint32_t>& openCells = scratch.openCells;  // those cells
    open.clear();
    size_t next = 0;
    int64_t k = 0;
    while (alpha < s.termination) {
      if (open.empty()) {  // jump over the gap to the next box
        if (next == hits.size()) break;
        k = std::max(k, int64_t(std::ceil(hits[next].enter / s.step - offset)));
      }
      const double t = (double(k) + offset) * s.step;
      ++k;
      const size_t firstNew = next;
      while (next < hits.size() && hits[next].enter <= t) open.push_back(uint32_t(next++));
      const bool closed = std::erase_if(open, [&](uint32_t h) { return !(t < hits[h].exit); }) > 0;
      if (closed || next != firstNew) {
        openCells.clear();
        for (uint32_t h : open) openCells.push_back(hits[h].cell);
      }
      if (open.empty()) continue;  // t fell just short of the next box
      const Vec3 p{org[0] + t * d[0], org[1] + t * d[1], org[2] + t * d[2]};
      const SampleOwner owner = nearestVoxelOwner(pool, p, openCells.data(), int(openCells.size()));
      if (owner.segment == kNoSegment) continue;
      const uint32_t table = (*scene.segmentTable)[owner.segment];
      if (table == kHiddenSegment) continue;
      const BrickCell& cell = pool.cells[owner.cell];
      const float* block = pool.block(uint32_t(owner.cell));
      const Vec3 q{p[0] - (cell.origin[0] - pool.border), p[1] - (cell.origin[1] - pool.border),
                   p[2] - (cell.origin[2] - pool.border)};
      const float value = trilinear(block, side, q[0], q[1], q[2]);
      const Rgba sample = (*scene.tables)[table].lookup(value);
      ++scratch.samples;
      if (!(sample.alpha > 0)) continue;
      std::array<float, 3> rgb = sample.rgb;
      if (s.shading) {
        Vec3 gradient;  // world units; in double, as differences of values near float's limits overflow
        for (int a = 0; a < 3; ++a) {
          Vec3 qa = q, qb = q;
          qa[a] += 1;
          qb[a] -= 1;
          gradient[a] = (double(trilinear(block, side, qa[0], qa[1], qa[2])) -
                         double(trilinear(block, side, qb[0], qb[1], qb[2]))) / (2 * scene.spacing[a]);
        }
        rgb = shade(rgb, gradient, halfway, s);
      }
      const float weight = (1 - alpha) * sample.alpha;
      for (int c = 0; c < 3; ++c) color[c] += weight * rgb[c];
      alpha += weight;
    }
  }
  for (int c = 0; c < 3; ++c) color[c] += (1 - alpha) * s.background[c];
  return color;
}

}  // namespace topovol
