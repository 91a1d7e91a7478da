// Transfer tables: sampling a transfer function per step and their transparency over ranges.
#include "render/transfer_table.h"

#include <algorithm>
#include <cmath>

namespace topovol {

TransferTable::TransferTable(const TransferFunction& tf, double lo, double hi, float stepRatio, int size)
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
}

bool TransferTable::transparentOver(double lo, double hi) const {
  auto position = [&](double v) {  // NaN (inf * 0, a constant volume's table: all entries alike) -> 0
    const double x = (v - lo_) * scale_;
    return x > 0 ? (x < last_ ? x : last_) : 0.0;
  };
  // lookup() interpolates between neighbouring entries, so the entries around both ends count.
  // (The ceiling by truncation, as positions are >= 0: std::ceil is a library call here, and this
  // runs for every voxel cell when a transfer function changes.)
  const double end = position(hi);
  const int first = static_cast<int>(position(lo)), last = static_cast<int>(end) + (static_cast<int>(end) < end);
  return opaqueBefore_[last + 1] - opaqueBefore_[first] == 0;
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
