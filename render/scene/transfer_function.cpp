// Transfer function evaluation and the named colour maps.
#include "render/scene/transfer_function.h"

#include <algorithm>
#include <cmath>

namespace topovol {

namespace {

using Rgb = std::array<double, 3>;

// Evenly spaced stops of the published tables.
const std::vector<Rgb> kViridis{
    {0.267004, 0.004874, 0.329415}, {0.278826, 0.175490, 0.483397}, {0.229739, 0.322361, 0.545706},
    {0.172719, 0.448791, 0.557885}, {0.127568, 0.566949, 0.550556}, {0.157851, 0.683765, 0.501686},
    {0.369214, 0.788888, 0.382914}, {0.678489, 0.863742, 0.189503}, {0.993248, 0.906157, 0.143936},
};
const std::vector<Rgb> kCoolWarm{
    {0.2298057, 0.298717966, 0.753683153},   {0.38301334, 0.50941904, 0.917387822},
    {0.552953156, 0.688929332, 0.995375608}, {0.722193294, 0.813952739, 0.976574709},
    {0.865395197, 0.86541021, 0.865395561},  {0.958852946, 0.769767752, 0.678007945},
    {0.958003065, 0.602842431, 0.481775914}, {0.869186849, 0.378313092, 0.300267182},
    {0.705673158, 0.01555616, 0.150232812},
};
const std::vector<Rgb> kGrayscale{{0, 0, 0}, {1, 1, 1}};

const std::vector<Rgb>* stopsOf(std::string_view name) {
  if (name == "viridis") return &kViridis;
  if (name == "cool-warm") return &kCoolWarm;
  if (name == "grayscale") return &kGrayscale;
  return nullptr;
}

// Index of the last point whose value is <= x (0 below the first), and the blend to the next.
template <class P> std::pair<std::size_t, double> locate(const std::vector<P>& points, double x) {
  const auto next = std::upper_bound(points.begin(), points.end(), x, [](double v, const P& p) { return v < p.value; });
  if (next == points.begin()) return {0, 0.0};
  if (next == points.end()) return {points.size() - 1, 0.0};
  const std::size_t i = static_cast<std::size_t>(next - points.begin()) - 1;
  const double span = points[i + 1].value - points[i].value;
  return {i, span > 0 ? (x - points[i].value) / span : 0.0};
}

bool inUnit(double x) { return x >= 0 && x <= 1; }

template <class P> std::string checkSorted(const std::vector<P>& points, const char* list) {
  if (points.empty()) return std::string(list) + " has no points";
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!std::isfinite(points[i].value))
      return std::string(list) + " point " + std::to_string(i) + ": value is not finite";
    if (i > 0 && points[i].value < points[i - 1].value)
      return std::string(list) + " point " + std::to_string(i) + ": values must not decrease";
  }
  return "";
}

}  // namespace

const std::vector<std::string>& colorMapNames() {
  static const std::vector<std::string> names{"grayscale", "viridis", "cool-warm"};
  return names;
}

bool namedColorMap(std::string_view name, double lo, double hi, std::vector<ColorPoint>& points) {
  const std::vector<Rgb>* stops = stopsOf(name);
  if (!stops) return false;
  points.clear();
  for (std::size_t i = 0; i < stops->size(); ++i)
    points.push_back({lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(stops->size() - 1), (*stops)[i]});
  return true;
}

std::string validateTransferFunction(const TransferFunction& tf) {
  if (std::string e = checkSorted(tf.opacity, "opacity"); !e.empty()) return e;
  if (std::string e = checkSorted(tf.color, "color"); !e.empty()) return e;
  for (std::size_t i = 0; i < tf.opacity.size(); ++i)
    if (!inUnit(tf.opacity[i].opacity)) return "opacity point " + std::to_string(i) + ": opacity must be in [0, 1]";
  for (std::size_t i = 0; i < tf.color.size(); ++i)
    for (double c : tf.color[i].srgb)
      if (!inUnit(c)) return "color point " + std::to_string(i) + ": components must be in [0, 1]";
  return "";
}

Rgba evaluate(const TransferFunction& tf, double value) {
  Rgba out;
  const auto [oi, ot] = locate(tf.opacity, value);
  const double a0 = tf.opacity[oi].opacity;
  out.alpha = static_cast<float>(ot > 0 ? a0 + ot * (tf.opacity[oi + 1].opacity - a0) : a0);
  const auto [ci, ct] = locate(tf.color, value);
  for (int k = 0; k < 3; ++k) {
    const double c0 = tf.color[ci].srgb[k];
    const double c = ct > 0 ? c0 + ct * (tf.color[ci + 1].srgb[k] - c0) : c0;
    out.rgb[k] = srgbToLinear(static_cast<float>(c));
  }
  return out;
}

float correctOpacity(float alpha, float stepRatio) {
  if (stepRatio <= 0 || alpha <= 0) return 0.0f;
  if (alpha >= 1) return 1.0f;
  return static_cast<float>(-std::expm1(static_cast<double>(stepRatio) * std::log1p(-static_cast<double>(alpha))));
}

float srgbToLinear(float c) { return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f); }
float linearToSrgb(float c) { return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f; }

}  // namespace topovol
