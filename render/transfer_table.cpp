// Transfer tables: sampling a transfer function per step, their transparency over ranges, and
// their integrals for pre-integrated steps.
#include "render/transfer_table.h"

#include <algorithm>
#include <cmath>

namespace topovol {

namespace {

// Extinction per voxel of an opaque entry, where -log(1 - 1) is infinite: a step of a thousandth
// of a voxel through it is still opaque to 1 - exp(-10).
constexpr double kMostExtinction = 1e4;

}  // namespace

TransferTable::TransferTable(const TransferFunction& tf, double lo, double hi, float stepRatio, bool integrals,
                             int size)
    : lo_(lo), stepRatio_(stepRatio) {
  const double span = hi - lo;  // 0 for a constant volume
  scale_ = span > 0 ? (size - 1) / span : 0;
  last_ = size - 1;
  entries_.resize(size + 1);
  rawAlpha_.resize(size + 1);
  for (int i = 0; i < size; ++i) {
    const double value = size > 1 ? lo + span * i / (size - 1) : lo;
    const Rgba e = evaluate(tf, value);
    entries_[i] = {e.rgb, correctOpacity(e.alpha, stepRatio)};
    rawAlpha_[i] = e.alpha;
    if (e.alpha > kExactAbove) exactFrom_ = std::min(exactFrom_, entries_[i].alpha);
  }
  entries_[size] = entries_[size - 1];
  rawAlpha_[size] = rawAlpha_[size - 1];
  opaqueBefore_.assign(entries_.size() + 1, 0);
  for (size_t i = 0; i < entries_.size(); ++i) opaqueBefore_[i + 1] = opaqueBefore_[i] + (entries_[i].alpha > 0);
  if (!integrals) return;
  rates_.resize(entries_.size());
  for (size_t i = 0; i < entries_.size(); ++i) {
    // An entry transparent after the correction has no extinction either, so that integrate() and
    // transparentOver() agree.
    const double extinction =
        entries_[i].alpha > 0 ? std::min(-std::log1p(-double(rawAlpha_[i])), kMostExtinction) : 0.0;
    rates_[i] = {float(extinction), float(extinction * entries_[i].rgb[0]), float(extinction * entries_[i].rgb[1]),
                 float(extinction * entries_[i].rgb[2])};
  }
  sums_.assign(entries_.size(), Sums{});
  for (size_t i = 1; i < entries_.size(); ++i) {
    const StepIntegrals whole = withinEntry(int(i - 1), 0, 1);
    const Sums& s = sums_[i - 1];
    sums_[i][0] = s[0] + whole.depth;
    for (int c = 0; c < 3; ++c) {
      sums_[i][c + 1] = s[c + 1] + whole.emitted[c];
      sums_[i][c + 4] = s[c + 4] + whole.moment[c] + s[0] * whole.emitted[c];
    }
  }
}

TransferTable::StepIntegrals TransferTable::withinEntry(int entry, double from, double to) const {
  // tau = a + b u and c tau = p + q u for u in [0, 1]; the depth from `from`, a (u - from) +
  // b (u^2 - from^2) / 2, times c tau integrated in closed form.
  const Rates& r0 = rates_[entry];
  const Rates& r1 = rates_[entry + 1];
  const double a = r0[0], b = double(r1[0]) - r0[0];
  auto depthTo = [&](double u) { return u * (a + 0.5 * b * u); };
  StepIntegrals out;
  out.depth = depthTo(to) - depthTo(from);
  for (int c = 0; c < 3; ++c) {
    const double p = r0[c + 1], q = double(r1[c + 1]) - r0[c + 1];
    auto emittedTo = [&](double u) { return u * (p + 0.5 * q * u); };
    auto momentTo = [&](double u) {  // of c tau times depthTo(u), from 0
      return u * u * (0.5 * p * a + u * ((0.5 * p * b + q * a) / 3 + 0.125 * q * b * u));
    };
    out.emitted[c] = emittedTo(to) - emittedTo(from);
    out.moment[c] = momentTo(to) - momentTo(from) - depthTo(from) * out.emitted[c];
  }
  return out;
}

TransferTable::StepIntegrals TransferTable::between(double a, double b) const {
  const int i = static_cast<int>(a), j = std::min(static_cast<int>(b), int(last_));
  if (i == j) return withinEntry(i, a - i, b - i);
  StepIntegrals out = withinEntry(i, a - i, 1);  // the rest of entry i
  const Sums& s0 = sums_[i + 1];
  const Sums& s1 = sums_[j];
  for (int c = 0; c < 3; ++c) {  // entries i + 1 to j - 1, whole
    const double emitted = s1[c + 1] - s0[c + 1];
    out.moment[c] += (s1[c + 4] - s0[c + 4]) - s0[0] * emitted + out.depth * emitted;
    out.emitted[c] += emitted;
  }
  out.depth += s1[0] - s0[0];
  const StepIntegrals tail = withinEntry(j, 0, b - j);  // the start of entry j
  for (int c = 0; c < 3; ++c) {
    out.moment[c] += tail.moment[c] + out.depth * tail.emitted[c];
    out.emitted[c] += tail.emitted[c];
  }
  out.depth += tail.depth;
  return out;
}

Rgba TransferTable::integrate(double front, double back, float lengthVoxels) const {
  Rgba out;
  if (transparentOver(std::min(front, back), std::max(front, back))) return out;
  const double a = position(front), b = position(back), lo = std::min(a, b), hi = std::max(a, b);
  constexpr double kShortest = 1e-6;  // entries; below it, the rates midway (their mean to 1e-12)
  const StepIntegrals in = hi - lo < kShortest ? StepIntegrals{} : between(lo, hi);
  if (!(in.depth > 0)) {  // one value, or no extinction between
    const double mid = 0.5 * (lo + hi);
    const int i = static_cast<int>(mid);
    const double f = mid - i;
    auto rate = [&](int c) { return rates_[i][c] + f * (double(rates_[i + 1][c]) - rates_[i][c]); };
    const double tau = rate(0);
    if (!(tau > 0)) return out;
    out.alpha = float(-std::expm1(-tau * double(lengthVoxels)));
    for (int c = 0; c < 3; ++c) out.rgb[c] = float(std::clamp(rate(c + 1) / tau, 0.0, 1.0));
    return out;
  }
  const double opticalDepth = in.depth / (hi - lo) * double(lengthVoxels);
  out.alpha = float(-std::expm1(-opticalDepth));
  if (!(out.alpha > 0)) return out;
  // Where the step is optically thick the chord is far from the transmittance: as that many
  // steps of optical depth 1 or less (at most kMostParts; beyond, the first parts are all that
  // show), each on its chord, composited front to back.
  constexpr int kMostParts = 16;
  const int parts = opticalDepth > 1 ? int(std::min(std::ceil(opticalDepth), double(kMostParts))) : 1;
  double transmitted = 1;
  std::array<double, 3> rgb{0, 0, 0};
  for (int k = 0; k < parts; ++k) {
    const double from = a + (b - a) * k / parts, to = k + 1 == parts ? b : a + (b - a) * (k + 1) / parts;
    const StepIntegrals part = parts == 1 ? in : between(std::min(from, to), std::max(from, to));
    if (!(part.depth > 0)) continue;
    const double alpha = -std::expm1(-part.depth / std::abs(to - from) * double(lengthVoxels) / parts);
    // Transmittance from the part's front at a value s, on the chord: 1 - (alpha / depth) * (the
    // depth from the front to s). From the top of the values down, that depth is the rest of the total.
    const double slope = alpha / part.depth, weights = part.depth * (1 - 0.5 * alpha);
    for (int c = 0; c < 3; ++c) {
      const double moment = from <= to ? part.moment[c] : part.depth * part.emitted[c] - part.moment[c];
      rgb[c] += transmitted * alpha * std::clamp((part.emitted[c] - slope * moment) / weights, 0.0, 1.0);
    }
    transmitted *= 1 - alpha;
  }
  for (int c = 0; c < 3; ++c) out.rgb[c] = float(std::clamp(rgb[c] / (1 - transmitted), 0.0, 1.0));
  return out;
}

bool TransferTable::transparentOver(double lo, double hi) const {
  // lookup() interpolates between neighbouring entries, so the entries around both ends count.
  // (The ceiling by truncation, as positions are >= 0: std::ceil is a library call here, and this
  // runs for every voxel cell when a transfer function changes.)
  const double end = position(hi);
  const int first = static_cast<int>(position(lo)), last = static_cast<int>(end) + (static_cast<int>(end) < end);
  return opaqueBefore_[last + 1] - opaqueBefore_[first] == 0;
}

float TransferTable::maxOpacityOver(double lo, double hi) const {
  const double end = position(hi);
  const int first = static_cast<int>(position(lo)), last = static_cast<int>(end) + (static_cast<int>(end) < end);
  float most = 0;
  for (int i = first; i <= last; ++i) most = std::max(most, entries_[i].alpha);
  return most;
}

void TransferTable::transparentOver(const float* lo, const float* hi, int n, bool* out) const {
  const float base = float(lo_), scale = float(scale_), end = float(last_) + 1;
  for (int i = 0; i < n; ++i) {
    // Written so that NaN (from inf * 0 at float's limits) clamps to the wide side.
    float a = (lo[i] - base) * scale - 1, b = (hi[i] - base) * scale + 2;
    a = a > 0 ? a : 0;
    a = a < end ? a : end;
    b = b < end ? b : end;
    b = b > 0 ? b : 0;
    out[i] = opaqueBefore_[static_cast<int>(b) + 1] - opaqueBefore_[static_cast<int>(a)] == 0;
  }
}

}  // namespace topovol
