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

constexpr double kChunkVoxels = 64;

// The spans of [ta, tb) to march, sorted: the union of the visible bricks' boxes, or all of it.
void collectSpans(const MarchScene& scene, const Vec3& org, const Vec3& d, double ta, double tb, MarchScratch& scratch) {
  std::vector<std::array<double, 2>>& spans = scratch.spans;
  spans.clear();
  if (!scene.settings.skipping) {
    spans.push_back({ta, tb});
    return;
  }
  scene.bvh->collect({float(org[0]), float(org[1]), float(org[2])}, {float(d[0]), float(d[1]), float(d[2])},
                     float(ta), float(tb), scratch.hits);
  std::vector<CellHit>& hits = scratch.hits.cells;
  scratch.cells += int64_t(hits.size());
  std::sort(hits.begin(), hits.end(), [](const CellHit& a, const CellHit& b) {
    return a.enter != b.enter ? a.enter < b.enter : a.cell < b.cell;
  });
  for (const CellHit& h : hits)
    if (!spans.empty() && h.enter <= spans.back()[1])
      spans.back()[1] = std::max(spans.back()[1], double(h.exit));
    else
      spans.push_back({h.enter, h.exit});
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
    Vec3 halfway{0, 0, 0};
    if (s.shading) {
      Vec3 h{s.towardsLight[0] - dir[0], s.towardsLight[1] - dir[1], s.towardsLight[2] - dir[2]};
      const double n = std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
      halfway = n > 0 ? Vec3{h[0] / n, h[1] / n, h[2] / n} : s.towardsLight;
    }
    const int side = pool.blockSide();
    const uint32_t* segmentTable = scene.segmentTable->data();
    const TransferTable* tables = scene.tables->data();
    // Composites the sample at t.
    auto addSample = [&](double t) {
      const Vec3 p{org[0] + t * d[0], org[1] + t * d[1], org[2] + t * d[2]};
      const SampleOwner owner = nearestVoxelOwner(pool, p);
      if (owner.segment == kNoSegment) return;
      const uint32_t table = segmentTable[owner.segment];
      if (table == kHiddenSegment) return;
      const BrickCell& cell = pool.cells[owner.cell];
      const float* block = pool.block(uint32_t(owner.cell));
      const Vec3 q{p[0] - (cell.origin[0] - pool.border), p[1] - (cell.origin[1] - pool.border),
                   p[2] - (cell.origin[2] - pool.border)};
      const Rgba sample = tables[table].lookup(trilinear(block, side, q[0], q[1], q[2]));
      ++scratch.samples;
      if (!(sample.alpha > 0)) return;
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
    };
    // Samples sit at (k + offset) * step whatever the spans, so skipping moves none of them: outside
    // the spans no sample has a visible owner, and the image is the same with skipping off. The ray
    // is collected a chunk at a time: most rays stop (opaque) long before they leave the volume.
    const double chunk = kChunkVoxels / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    int64_t k = 0;
    for (double ta = t0; ta < t1 && alpha < s.termination;) {
      const double tb = std::min(t1, ta + chunk);
      collectSpans(scene, org, d, ta, tb, scratch);
      for (const auto& [enter, exit] : scratch.spans) {
        k = std::max(k, int64_t(std::ceil(enter / s.step - offset)));
        for (double t = (double(k) + offset) * s.step; t < exit && alpha < s.termination;
             t = (double(++k) + offset) * s.step)
          addSample(t);
        if (alpha >= s.termination) break;
      }
      ta = tb;
    }
  }
  for (int c = 0; c < 3; ++c) color[c] += (1 - alpha) * s.background[c];
  return color;
}

}  // namespace topovol
