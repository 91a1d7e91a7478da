// A transfer function sampled once per frame setting into a table, so that a ray sample costs one
// interpolated lookup instead of two binary searches: colours linear, opacities already corrected
// for the step.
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
  // tested).
  TransferTable(const TransferFunction& tf, double lo, double hi, float stepRatio, int size = 4096);

  Rgba lookup(double value) const {
    double x = (value - lo_) * scale_;
    x = x > 0 ? (x < last_ ? x : last_) : 0;  // NaN (inf * 0 in a constant volume's table) -> 0
    const int i = static_cast<int>(x);
    const float f = static_cast<float>(x - i);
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

  // Whether lookup() gives opacity 0 for every value in [lo, hi]: a region whose values all lie
  // there is invisible and need not be marched. O(1).
  bool transparentOver(double lo, double hi) const;
  // The same for n ranges at once (out[i] for [lo[i], hi[i]]), in float and cheaper, but answering
  // false where rounding leaves it in doubt (an entry of slack at each end): a true is always right.
  void transparentOver(const float* lo, const float* hi, int n, bool* out) const;

 private:
  double lo_ = 0, scale_ = 0, last_ = 0;
  float stepRatio_ = 1;
  std::vector<Entry> entries_;     // size + 1: the last repeated, so lookup never reads past the end
  std::vector<float> rawAlpha_;    // per entry, the opacity as the transfer function gives it
  float exactFrom_ = INFINITY;     // the least corrected opacity of an entry whose raw one exceeds kExactAbove
  std::vector<int> opaqueBefore_;  // entries with opacity > 0 before each index
};

}  // namespace topovol
