// Paths through the medium: the majorants along a ray, delta and ratio tracking, the estimator.
#include "render/path_tracer.h"

#include <algorithm>
#include <cmath>

#include "render/path_sampling.h"
#include "render/ray_clip.h"

namespace topovol {

namespace {

using namespace path;

constexpr double kRouletteBelow = 0.1;  // ratio tracking plays Russian roulette under this transmittance
constexpr int kRouletteFrom = 3;        // bounces before a path's throughput plays it

// A ray in index space; t is the world distance from its origin, [t0, t1] its part in the box of
// the visible leaves.
struct TrackRay {
  Vec3 org{}, d{}, inv{};  // inv: 1 / d per axis
  double t0 = 0, t1 = 0;
};

bool startTrack(const PathScene& s, const Vec3& from, const Vec3& dir, TrackRay& r) {
  for (int a = 0; a < 3; ++a) {
    r.org[a] = (from[a] - s.origin[a]) / s.spacing[a];
    r.d[a] = dir[a] / s.spacing[a];
    r.inv[a] = 1 / r.d[a];
  }
  // Only the part of the ray where something is visible: outside it no collision is drawn.
  return clipToBox(r.org, r.d, s.medium.visibleLo, s.medium.visibleHi, r.t0, r.t1) && fitsFloatRay(r.org, r.d, r.t1);
}

Vec3 pointAt(const TrackRay& r, double t) {
  return {r.org[0] + t * r.d[0], r.org[1] + t * r.d[1], r.org[2] + t * r.d[2]};
}

// The part [a, b] of the ray within the box [lo, hi], by the slabs (inverse direction `inv`;
// an axis the ray runs along gives infinities or NaN there, which the comparisons drop).
inline void slabs(const TrackRay& r, const Vec3& lo, const Vec3& hi, double& a, double& b) {
  for (int k = 0; k < 3; ++k) {
    const double u = (lo[k] - r.org[k]) * r.inv[k], v = (hi[k] - r.org[k]) * r.inv[k];
    a = std::max(a, std::min(u, v));
    b = std::min(b, std::max(u, v));
  }
}

// Calls piece(a, b, majorant) for the parts [a, b) of the ray in the volume in one majorant region
// each (the points whose nearest voxel lies in one region: a 3D walk over the regions' grid) and
// in its box of visible cells, in order, with that region's majorant; not where it is 0 (nothing
// shown is visible there: no collision is drawn). From a region at distance k >= 2 from any with
// a majorant (regionDistances) it jumps past the empty cube around it. Stops, returning false,
// when piece does.
template <class F> bool walkRegions(const PathScene& s, const TrackRay& r, F&& piece) {
  const double t0 = r.t0, t1 = r.t1;
  const BrickPool& pool = *s.medium.pool;
  const std::array<int64_t, 3> n = regionGrid(pool);
  const Vec3 p = pointAt(r, t0);
  std::array<int64_t, 3> c;
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(int64_t(std::floor((p[a] + 0.5) / kRegionSide)), int64_t{0}, n[a] - 1);
  auto leave = [&](int a) {  // where the ray leaves region c along axis a
    if (r.d[a] > 0 && c[a] + 1 < n[a]) return (double(kRegionSide * (c[a] + 1)) - 0.5 - r.org[a]) / r.d[a];
    if (r.d[a] < 0 && c[a] > 0) return (double(kRegionSide * c[a]) - 0.5 - r.org[a]) / r.d[a];
    return double(INFINITY);
  };
  // Region c's piece [from, to), clipped to its box, to piece with its majorant (c has one, so its
  // leaf is in the pool); false if piece stops the walk.
  auto visit = [&](double from, double to) {
    const int32_t leaf = pool.leafIndex[c[0] / kRegionsPerAxis +
                                        pool.leafDims[0] * (c[1] / kRegionsPerAxis + pool.leafDims[1] * (c[2] / kRegionsPerAxis))];
    const int64_t i = c[0] % kRegionsPerAxis + kRegionsPerAxis * (c[1] % kRegionsPerAxis + kRegionsPerAxis * (c[2] % kRegionsPerAxis));
    const size_t region = size_t(leaf) * kRegionsPerLeaf + size_t(i);
    Vec3 lo, hi;
    regionBoxBounds(s.medium.regionBox[region], {kRegionSide * c[0], kRegionSide * c[1], kRegionSide * c[2]}, lo, hi);
    double a = from, b = to;
    slabs(r, lo, hi, a, b);
    return !(b > a) || piece(a, b, double(s.medium.majorant[region]));
  };
  // From region c at distance k >= 2 from any with a majorant: to the region past the cube of
  // those within k - 1 of c, where the ray leaves it (the others' axes at the point it leaves,
  // kept in the cube against rounding). False if that is past the walk's end or the grid.
  auto skip = [&](int k, double& t) {
    double exit = INFINITY;
    int axis = -1;
    for (int a = 0; a < 3; ++a) {
      if (r.d[a] == 0) continue;
      const double face = double(kRegionSide * (r.d[a] > 0 ? c[a] + k : c[a] - k + 1)) - 0.5;
      const double leaves = (face - r.org[a]) * r.inv[a];
      if (leaves < exit) exit = leaves, axis = a;
    }
    if (!(exit < t1)) return false;
    t = std::max(t, exit);
    const Vec3 at = pointAt(r, t);
    for (int a = 0; a < 3; ++a)
      if (a != axis) c[a] = std::clamp(int64_t(std::floor((at[a] + 0.5) / kRegionSide)), std::max(c[a] - k + 1, int64_t{0}),
                                       std::min(c[a] + k - 1, n[a] - 1));
    c[axis] += r.d[axis] > 0 ? k : -k;
    return c[axis] >= 0 && c[axis] < n[axis];
  };
  double t = t0;
  std::array<double, 3> out{leave(0), leave(1), leave(2)};  // only the axis stepped along changes
  for (int64_t steps = n[0] + n[1] + n[2] + 3; steps-- > 0 && t < t1;) {
    const int k = s.medium.regionDistance[size_t(c[0] + n[0] * (c[1] + n[1] * c[2]))];
    if (k >= 2) {
      if (!skip(k, t)) break;
      out = {leave(0), leave(1), leave(2)};
      continue;
    }
    const int a = int(std::min_element(out.begin(), out.end()) - out.begin());
    const double end = std::min(out[a], t1);
    if (k == 0 && end > t && !visit(t, end)) return false;
    t = std::max(t, end);
    if (!(out[a] < t1)) break;
    c[a] += r.d[a] > 0 ? 1 : -1;
    out[a] = leave(a);
  }
  return true;
}

double exponential(PathRandom& rng) { return -std::log1p(-rng.next()); }

struct Flight {
  enum class End { Escaped, Collided, Capped } end = End::Escaped;
  double t = 0;
  MediumPoint medium;
};

// Calls visit(t, majorant, medium) at each tentative collision along the ray, at the majorants'
// rate (an optical depth drawn, spent piece by piece, drawn anew after each), until visit returns
// false. Sets `capped` and stops once the path's budget of collisions is spent.
template <class F>
void tentativeCollisions(const PathScene& s, const TrackRay& r, PathRandom& rng, PathScratch& scratch,
                         int64_t& budget, bool& capped, F&& visit) {
  double depth = exponential(rng);
  walkRegions(s, r, [&](double a, double b, double majorant) {
    for (double t = a; majorant > 0;) {
      const double room = (b - t) * majorant;
      if (depth >= room) {
        depth -= room;
        return true;
      }
      t += depth / majorant;
      ++scratch.collisions;
      if (--budget < 0) return capped = true, false;
      if (!visit(t, majorant, mediumAt(s.medium, pointAt(r, t)))) return false;
      depth = exponential(rng);
    }
    return true;
  });
}

// Delta tracking: where the ray's first real collision is, if any. Each tentative collision is
// real with probability sigma / majorant (1 where rounding at a region's face puts a point's sigma
// above it).
Flight freeFlight(const PathScene& s, const TrackRay& r, PathRandom& rng, PathScratch& scratch, int64_t& budget) {
  Flight out;
  bool capped = false;
  tentativeCollisions(s, r, rng, scratch, budget, capped, [&](double t, double majorant, const MediumPoint& m) {
    if (!(rng.next() * majorant < m.sigma)) return true;
    out = {Flight::End::Collided, t, m};
    return false;
  });
  if (capped) out.end = Flight::End::Capped;
  return out;
}

// The running transmittance of ratio tracking after a tentative collision: times 1 - sigma /
// majorant, with Russian roulette once it falls below kRouletteBelow. 0 ends the walk.
double ratioStep(double transmittance, double sigma, double majorant, PathRandom& rng) {
  transmittance *= std::max(0.0, 1 - sigma / majorant);
  if (transmittance >= kRouletteBelow) return transmittance;
  return rng.next() * kRouletteBelow < transmittance ? kRouletteBelow : 0;
}

// Ratio tracking: an unbiased estimate of the transmittance from `from` along unit `dir` to the
// volume's end, the product of 1 - sigma / majorant over the tentative collisions.
double transmittance(const PathScene& s, const Vec3& from, const Vec3& dir, PathRandom& rng, PathScratch& scratch,
                     int64_t& budget) {
  TrackRay r;
  if (!startTrack(s, from, dir, r)) return 1;
  double out = 1;
  bool capped = false;
  tentativeCollisions(s, r, rng, scratch, budget, capped, [&](double, double majorant, const MediumPoint& m) {
    return (out = ratioStep(out, m.sigma, majorant, rng)) > 0;
  });
  return capped ? 0 : out;
}

}  // namespace

std::array<float, 4> tracePath(const PathScene& s, const Vec3& eye, const Vec3& dir, uint64_t pixel, int pass,
                               PathScratch& scratch) {
  const PathLights& lights = s.lights;
  const Sky sky{lights.skyTop, lights.skyBottom, lights.skyMap, lights.skyStrength, lights.cosSkyTurn, lights.sinSkyTurn};
  PathRandom rng(pixel, pass);
  std::array<double, 3> radiance{0, 0, 0}, throughput{1, 1, 1};
  auto gather = [&](const std::array<float, 3>& light, double weight) {
    for (int c = 0; c < 3; ++c) radiance[c] += throughput[c] * double(light[c]) * weight;
  };
  int64_t budget = kMostCollisions;
  Vec3 from = eye, d = dir;
  float met = 1;
  for (int bounce = 0;; ++bounce) {
    TrackRay r;
    const Flight f = startTrack(s, from, d, r) ? freeFlight(s, r, rng, scratch, budget) : Flight{};
    if (f.end == Flight::End::Capped) {
      ++scratch.capped;
      break;
    }
    if (f.end == Flight::End::Escaped) {
      if (bounce == 0) met = 0;
      gather(bounce == 0 && !lights.skyVisible ? lights.background : sky(d), 1);
      break;
    }
    for (int a = 0; a < 3; ++a) from[a] += f.t * d[a];
    const uint32_t table = f.medium.table;
    if (s.medium.emission[table] > 0) gather(f.medium.albedo, s.medium.emission[table]);
    for (int c = 0; c < 3; ++c) throughput[c] *= double(f.medium.albedo[c]);
    if (!(throughput[0] > 0 || throughput[1] > 0 || throughput[2] > 0)) break;
    const double g = s.medium.g[table];
    if (!isBlack(lights.sun)) {
      const Vec3 w = sampleCone(lights.towardsSun, lights.cosSunRadius, rng.next(), rng.next());
      gather(lights.sun, henyeyGreenstein(g, dot(d, w)) * transmittance(s, from, w, rng, scratch, budget));
    }
    const Vec3 w = sampleHenyeyGreenstein(d, g, rng.next(), rng.next());
    if (bounce >= s.maxBounces) {  // the last: the sky along w, without further collisions
      if (!sky.dark()) gather(sky(w), transmittance(s, from, w, rng, scratch, budget));
      break;
    }
    if (bounce + 1 >= kRouletteFrom) {
      const double keep = std::max({throughput[0], throughput[1], throughput[2]});
      if (keep < 1) {
        if (rng.next() >= keep) break;
        for (double& t : throughput) t /= keep;
      }
    }
    d = w;
  }
  return {float(radiance[0]), float(radiance[1]), float(radiance[2]), met};
}

}  // namespace topovol
