// Exact boundaries along a ray: where the step between two samples crosses from one segment into
// another, and the split of that step's colour (internal to render/ray_marcher.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "render/ray_sample.h"

namespace topovol::march {

// The point a fraction of the way along the step from sample `from` to the next, which lies in
// `leaf` at block position q: within one leaf from their block positions (no lookup, as the
// points whose nearest voxel lies in a leaf make a box), else read afresh.
template <class T> PointRead pointOnStep(const MarchScene& scene, const RayState& r, const RayState::Sample& from,
                                         int32_t leaf, const std::array<float, 3>& q, double fraction,
                                         const T* blocks) {
  const BrickPool& pool = *scene.pool;
  if (from.leaf != leaf)
    return readPoint(pool, pointAt(r, (double(from.k) + r.offset + fraction) * scene.settings.step), blocks);
  PointRead out{leaf, {}, 0};
  for (int a = 0; a < 3; ++a) out.q[a] = from.q[a] + float(fraction) * (q[a] - from.q[a]);
  out.value = trilinear(blocks + int64_t(leaf) * pool.blockSize(), pool.blockSide(), out.q[0], out.q[1], out.q[2]);
  return out;
}

// Where along the step from sample `from` to the next (in `leaf` at q, of value `value`), as a
// fraction of it, the field crosses s: bisection on the field itself, as its values along a ray
// are curved (near a peak a straight line between the samples would cut the segment short, and
// always on the same side), then a straight line in the last interval.
template <class T> float crossing(const MarchScene& scene, const RayState& r, const RayState::Sample& from,
                                  int32_t leaf, const std::array<float, 3>& q, float value, float s,
                                  const T* blocks) {
  constexpr int kHalvings = 5;  // to 1/32 of the step
  double lo = 0, hi = 1;
  float fLo = from.value, fHi = value;
  for (int i = 0; i < kHalvings; ++i) {
    const double mid = 0.5 * (lo + hi);
    const PointRead at = pointOnStep(scene, r, from, leaf, q, mid, blocks);
    if (at.leaf < 0) break;
    if ((at.value - s) * (fLo - s) > 0)
      lo = mid, fLo = at.value;
    else
      hi = mid, fHi = at.value;
  }
  return float(lo + (hi - lo) * std::clamp((s - fLo) / (fHi - fLo), 0.0f, 1.0f));
}

// Where along the step from sample `from` (of segment `before`) to the next (in `leaf` at q), as a
// fraction of it, the exact rule stops giving `before`, and the field's value there: bisection on
// the rule itself, for a step whose two segments no single node value separates (two branches
// above one saddle, or a step across more than one boundary).
template <class T> std::pair<float, float> segmentChange(const MarchScene& scene, const RayState& r,
                                                         const RayState::Sample& from, uint32_t before, int32_t leaf,
                                                         const std::array<float, 3>& q, const T* blocks) {
  constexpr int kHalvings = 5;  // to 1/32 of the step
  double lo = 0, hi = 1;
  float fLo = from.value;
  for (int i = 0; i < kHalvings; ++i) {
    const double mid = 0.5 * (lo + hi);
    const PointRead at = pointOnStep(scene, r, from, leaf, q, mid, blocks);
    if (at.leaf >= 0 && exactSegmentAt(scene, at.leaf, blocks, at.q, at.value) == before)
      lo = mid, fLo = at.value;
    else
      hi = mid;
  }
  return {float(0.5 * (lo + hi)), fLo};
}

// Whether the step from sample `last` to sample k (of table `table`) may cross a segment boundary.
inline bool mayCrossBoundary(const RayState::Sample& last, int64_t k, uint32_t table) {
  return last.k == k - 1 && last.table != table && last.leaf >= 0;
}

// With exact boundaries, the fraction of the step from the previous sample to this one that lies
// before the boundary between their segments, and the value there (the isosurface of their shared
// node's value where it lies between the samples; else where the rule changes); nothing if the
// step crosses none.
template <class T> std::optional<std::pair<float, float>> boundaryInStep(const MarchScene& scene, const RayState& r,
                                                                         const RayState::Sample& last, int64_t k,
                                                                         uint32_t table, int32_t leaf, const T* blocks,
                                                                         const std::array<float, 3>& q, float value,
                                                                         uint32_t segment) {
  if (!mayCrossBoundary(last, k, table)) return std::nullopt;
  const uint32_t before =
      last.segment != kSegmentNotRead ? last.segment : exactSegmentAt(scene, last.leaf, blocks, last.q, last.value);
  const uint32_t after = segment != kSegmentNotRead ? segment : exactSegmentAt(scene, leaf, blocks, q, value);
  if (before == kNoSegment || after == kNoSegment || before == after) return std::nullopt;
  const float s = sharedNodeValue(*scene.hierarchy, before, after);
  if ((s - last.value) * (s - value) < 0) return std::pair{crossing(scene, r, last, leaf, q, value, s, blocks), s};
  return segmentChange(scene, r, last, before, leaf, q, blocks);
}

// The sample k of a ray, read afresh (the marcher keeps what it needs as it goes; this is for a
// sample it skipped): its leaf (-1: none), value and table, under the scene's rule.
template <class T> RayState::Sample probe(const MarchScene& scene, const RayState& r, int64_t k, const T* blocks) {
  const double t = (double(k) + r.offset) * scene.settings.step;
  if (t < r.t0) return {k, kNoTable, 0, {}, -1};  // outside the volume
  const Vec3 p = pointAt(r, t);
  const PointRead read = readPoint(*scene.pool, p, blocks);
  RayState::Sample out{k, kNoTable, read.value, read.q, read.leaf};
  if (out.leaf < 0) return out;
  out.table = (*scene.tableOfLeaf)[out.leaf];
  if (out.table == kMixedLeaf) {
    out.segment = scene.hierarchy ? exactSegmentAt(scene, out.leaf, blocks, out.q, out.value)
                                  : nearestVoxelSegment(*scene.pool, uint32_t(out.leaf), nearestVoxel(*scene.pool, p));
    out.table = tableOf(*scene.tableOfSegment, out.segment);
  }
  return out;
}

// The colour of the part of a step before a boundary at `fraction` of it, where the field has
// value `boundary`, under the table of the sample `previous` that starts the step.
inline Rgba beforeBoundary(const MarchScene& scene, const RayState::Sample& previous, float fraction, float boundary) {
  if (previous.table == kNoTable) return {};
  const TransferTable& table = (*scene.tables)[previous.table];
  if (scene.settings.preintegrated)
    return table.integrate(previous.value, boundary, fraction * scene.settings.stepVoxels);
  Rgba before = table.lookup(0.5f * (previous.value + boundary));
  before.alpha = correctOpacity(before.alpha, fraction);
  return before;
}

// With exact boundaries, a step crossing one is split there: returns the part before it (the
// previous segment's transfer function at the mean value of that part) and leaves the rest in
// `sample`, each with its opacity corrected for its share of the step.
// Inlined in the marcher's loop, where most steps cross no boundary.
template <class T>
[[gnu::always_inline]] inline Rgba splitStep(const MarchScene& scene, const RayState& r, uint32_t table,
                                             uint32_t segment, int32_t leaf, const T* blocks,
                                             const std::array<float, 3>& q, float value, Rgba& sample) {
  // Entering after a sample the marcher skipped: read that one afresh.
  const bool skipped = r.last.k != r.k - 1 ? table != kNoTable : std::isnan(r.last.value) && r.last.table != table;
  Rgba before;
  // Most steps stay in one table (tested here, inline, as the call costs more than the test).
  if (!skipped && !mayCrossBoundary(r.last, r.k, table)) return before;
  const RayState::Sample previous = skipped ? probe(scene, r, r.k - 1, blocks) : r.last;
  if (const auto split = boundaryInStep(scene, r, previous, r.k, table, leaf, blocks, q, value, segment)) {
    const auto [fraction, boundary] = *split;
    before = beforeBoundary(scene, previous, fraction, boundary);
    sample.alpha = correctOpacity(sample.alpha, 1 - fraction);
  }
  return before;
}

// A pre-integrated step ending at this sample (of `table`, `segment`, at `value`), as its parts
// before a boundary and after it (all of it when it crosses none). With exact boundaries split as
// splitStep splits it, each part over the values it runs through under its side's table; with
// the voxel rule not split. A step whose two samples take different tables and is not split takes
// the sample's table at its own value (as a point sample would): the values between were those of
// another transfer function. The sample before is read afresh when the marcher skipped it, so
// skipping changes no part.
template <bool exact, class T>
std::pair<Rgba, Rgba> integratedStep(const MarchScene& scene, const RayState& r, uint32_t table, uint32_t segment,
                                     int32_t leaf, const T* blocks, const std::array<float, 3>& q, float value) {
  const float length = scene.settings.stepVoxels;
  const bool known = r.last.k == r.k - 1 && !std::isnan(r.last.value);  // (NaN: skipped in a transparent cell)
  const RayState::Sample previous = known ? r.last : probe(scene, r, r.k - 1, blocks);
  if constexpr (exact) {
    if (mayCrossBoundary(previous, r.k, table))
      if (const auto split = boundaryInStep(scene, r, previous, r.k, table, leaf, blocks, q, value, segment)) {
        const auto [fraction, boundary] = *split;
        const Rgba after = table == kNoTable ? Rgba{}
                                             : (*scene.tables)[table].integrate(boundary, value, (1 - fraction) * length);
        return {beforeBoundary(scene, previous, fraction, boundary), after};
      }
  }
  if (table == kNoTable) return {};
  const float front = previous.leaf >= 0 && previous.table == table ? previous.value : value;
  return {Rgba{}, (*scene.tables)[table].integrate(front, value, length)};
}

}  // namespace topovol::march
