// A transfer function sampled once per frame setting into a table, so that a ray sample costs one
// interpolated lookup instead of two binary searches: colours linear, opacities already corrected
// for the step. Optionally also its integrals over values, for pre-integrated steps.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "render/scene/scene.h"

namespace topovol {

class TransferTable {
  struct alignas(16) Entry {  // so that a lookup's two entries share one cache line or span two
    std::array<float, 3> rgb;
    float alpha;  // corrected for the step
  };
  static constexpr float kExactAbove = 0.9f;

 public:
  // `size` entries spanning the values [lo, hi] (the volume's range); `stepRatio` is the step over
  // the unit step the opacities are given for. Exact at the entries; between them, colours and
  // opacities are interpolated linearly (with 4096 entries over an 8-bit range the largest
  // difference from evaluate() + correctOpacity() is 5e-3, at a ramp from 0 to 0.9 over one value;
  // tested). With `integrals`, integrate() can be called too.
  TransferTable(const TransferFunction& tf, double lo, double hi, float stepRatio, bool integrals = false,
                int size = 4096);

  Rgba lookup(double value) const {
    const double x = position(value);
    const int i = static_cast<int>(x);
    return interpolate(i, static_cast<float>(x - i));
  }
  // lookup() once the value's place in the entries is known: entry i and the fraction f past it.
  Rgba interpolate(int i, float f) const {
    const Entry& a = entries_[i];
    const Entry& b = entries_[i + 1];
    Rgba out;
    if (a.alpha == 0 && b.alpha == 0) return out;  // transparent: most samples, often
    for (int c = 0; c < 3; ++c) out.rgb[c] = a.rgb[c] * (1 - f) + b.rgb[c] * f;
    out.alpha = a.alpha * (1 - f) + b.alpha * f;
    // Corrected opacity climbs like (1 - alpha)^ratio: steeper than any table near alpha = 1 when
    // the step is below the unit one. There it is computed from the uncorrected opacity instead.
    if (std::max(a.alpha, b.alpha) >= exactFrom_) {
      const float rawA = rawAlpha_[i], rawB = rawAlpha_[i + 1];
      if (std::max(rawA, rawB) > kExactAbove) out.alpha = correctOpacity(rawA * (1 - f) + rawB * f, stepRatio_);
    }
    return out;
  }

  // Where values fall in the entries (position(): (value - lo) * scale, clamped to [0, last]), for
  // a vectorized lookup() that then calls interpolate().
  struct Layout {
    double lo, scale, last;
  };
  Layout layout() const { return {lo_, scale_, last_}; }

  // Whether lookup() gives opacity 0 for every value in [lo, hi]: a region whose values all lie
  // there is invisible and need not be marched. O(1).
  bool transparentOver(double lo, double hi) const;
  // The same for n ranges at once (out[i] for [lo[i], hi[i]]), in float and cheaper, but answering
  // false where rounding leaves it in doubt (an entry of slack at each end): a true is always right.
  void transparentOver(const float* lo, const float* hi, int n, bool* out) const;

  // The most opacity lookup() gives a value in [lo, hi]: the greatest of the entries around it
  // (interpolation never exceeds them). O(entries in the range).
  float maxOpacityOver(double lo, double hi) const;

  // Pre-integrated classification (Engel et al. 2001): a step `lengthVoxels` long along which the
  // value runs linearly from `front` to `back`, integrated over the values between, from integral
  // functions of the value (no 2D table, so any length: a step split at a boundary keeps its
  // parts' shares). Opacity exact: 1 - exp(-length * mean extinction). Colour: the mean of colour
  // times extinction weighted by the transmittance from the front, the transmittance taken on the
  // chord from 1 to 1 - opacity (exact for one colour; to second order in the step's optical depth
  // otherwise). A thin feature between two samples still counts. Zero wherever
  // transparentOver(front, back) holds. Values beyond the table's range (the volume's values never
  // are) are taken as its ends. Needs the table made with `integrals`.
  Rgba integrate(double front, double back, float lengthVoxels) const;

 private:
  // Where a value falls in the entries, clamped to them; NaN (inf * 0 in a constant volume's
  // table, where all entries are alike) -> 0.
  double position(double value) const {
    const double x = (value - lo_) * scale_;
    return x > 0 ? (x < last_ ? x : last_) : 0;
  }
  // Per entry, extinction tau (per voxel) and tau times each colour channel c: linear between
  // entries. Their integrals over values from entry 0, in entry widths: E = int tau, K = int c tau
  // (per channel) and G = int c tau E (per channel), in that order.
  using Rates = std::array<float, 4>;
  using Sums = std::array<double, 7>;
  // Over the values from position a to b >= a: the integrals of tau (depth) and of c tau
  // (emitted), and of c tau times the depth from a (moment). Summed piecewise, relative to a, so
  // that a short step loses no digits to the sums' size.
  struct StepIntegrals {
    double depth = 0;
    std::array<double, 3> emitted{0, 0, 0}, moment{0, 0, 0};
  };
  StepIntegrals withinEntry(int entry, double from, double to) const;
  StepIntegrals between(double a, double b) const;


  double lo_ = 0, scale_ = 0, last_ = 0;
  float stepRatio_ = 1;
  std::vector<Entry> entries_;     // size + 1: the last repeated, so lookup never reads past the end
  std::vector<float> rawAlpha_;    // per entry, the opacity as the transfer function gives it
  float exactFrom_ = INFINITY;     // the least corrected opacity of an entry whose raw one exceeds kExactAbove
  std::vector<int> opaqueBefore_;  // entries with opacity > 0 before each index
  std::vector<Rates> rates_;       // with integrals: size + 1, as entries_
  std::vector<Sums> sums_;         // with integrals: sums_[i] from entry 0 to entry i
};

}  // namespace topovol
