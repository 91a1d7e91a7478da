// Transfer functions: a piecewise-linear opacity over data values and a colour map, evaluated per
// sample by the ray marcher, and given to each segment group of a scene.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace topovol {

struct OpacityPoint {
  double value = 0;
  double opacity = 0;  // in [0, 1], per unit step (see correctOpacity)
  bool operator==(const OpacityPoint&) const = default;
};

struct ColorPoint {
  double value = 0;
  std::array<double, 3> srgb{0, 0, 0};  // sRGB-encoded, as colour maps are published
  bool operator==(const ColorPoint&) const = default;
};

struct Rgba {
  std::array<float, 3> rgb{0, 0, 0};  // linear RGB, for compositing
  float alpha = 0;
};

// Both lists are sorted by value and non-empty; outside their range the end values hold.
struct TransferFunction {
  std::vector<OpacityPoint> opacity;
  std::vector<ColorPoint> color;
  std::string colorMapName;  // the named map `color` came from, or empty for explicit points
  // For the path tracer: the Henyey-Greenstein phase function's g in (-1, 1) (> 0: forward), and
  // the radiance each unit of optical depth emits, as a multiple of the colour (1: the marcher's
  // emission-absorption look).
  double g = 0, emission = 0;
  bool operator==(const TransferFunction&) const = default;
};

// The names namedColorMap knows: grayscale, viridis, cool-warm.
const std::vector<std::string>& colorMapNames();

// The control points of a named map stretched over [lo, hi]; false for an unknown name.
// viridis: matplotlib's table (CC0), every 32nd entry; cool-warm: Moreland's 33-entry table
// (2009), every 4th entry; grayscale: black to white.
bool namedColorMap(std::string_view name, double lo, double hi, std::vector<ColorPoint>& points);

// Checks what a TransferFunction promises (non-empty, sorted, finite, opacities and colours in
// [0, 1]); returns an empty string or what is wrong, naming the list and the point.
std::string validateTransferFunction(const TransferFunction& tf);

// Colour (interpolated in sRGB, then made linear) and opacity at `value`. Cost: two binary searches.
Rgba evaluate(const TransferFunction& tf, double value);

// Opacity over a step of `stepRatio` (step / the unit step the opacity is given for):
// 1 - (1 - alpha)^stepRatio, computed as -expm1(stepRatio * log1p(-alpha)) so that it stays exact
// for alpha near 0 and near 1. alpha = 1 stays 1, a zero step gives 0.
float correctOpacity(float alpha, float stepRatio);

// sRGB transfer curve, both ways (IEC 61966-2-1).
float srgbToLinear(float c);
float linearToSrgb(float c);

}  // namespace topovol
