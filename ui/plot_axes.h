// Axes for the window's plots: tick values at 1-2-5 steps (or powers of ten), and a plot frame
// with ticks, their values and the axes' titles drawn around the area the data goes in.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace topovol {

// At most `most` (>= 2) tick values in [lo, hi], evenly spaced at 1, 2 or 5 times a power of ten
// (for lo == hi, or a non-finite range, just lo).
std::vector<double> niceTicks(double lo, double hi, int most);

// Powers of ten from 1 to at least `highest` (for an axis of counts on a log scale).
std::vector<double> decadeTicks(double highest);

// A tick value as its label: up to 3 significant digits, no trailing zeros ("0.25", "1e+04").
std::string tickLabel(double value);

struct Axis {
  double lo = 0, hi = 1;
  std::string title;
  bool logCounts = false;  // positions are log10(1 + count), ticks at powers of ten
};

// Draws a frame with ticks, values and titles in the current ImGui window over the rectangle
// [corner, corner + size] (screen pixels) and returns the rectangle the data goes in.
std::array<float, 4> drawPlotFrame(std::array<float, 2> corner, std::array<float, 2> size, const Axis& x,
                                   const Axis& y);

}  // namespace topovol
