// Transfer tables: lookups follow evaluate and correctOpacity; transparency tests are never
// wrongly true.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "render/transfer_table.h"
#include "tests/support/render_scenes.h"

using namespace topovol;
using namespace topovol::test;

TEST_CASE("the transfer table follows evaluate and correctOpacity", "[render]") {
  TransferFunction tf = ramp(0, 255, 0.8);
  tf.opacity = {{0, 0}, {40, 0}, {41, 0.9}, {200, 0.2}, {255, 1}};
  for (float ratio : {0.25f, 1.0f, 4.0f}) {
    const TransferTable table(tf, 0, 255, ratio);
    double worst = 0;
    for (double v = -10; v <= 265; v += 0.013) {
      const Rgba exact = evaluate(tf, v), fast = table.lookup(v);
      // Within one table entry of a kink the table interpolates across it.
      const bool nearKink = std::abs(v - 40) < 0.07 || std::abs(v - 41) < 0.07 || std::abs(v - 200) < 0.07;
      if (nearKink) continue;
      worst = std::max(worst, double(std::abs(correctOpacity(exact.alpha, ratio) - fast.alpha)));
      if (exact.alpha == 0) continue;  // a transparent sample's colour is never used (the table skips it)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::abs(exact.rgb[c] - fast.rgb[c])));
    }
    CHECK(worst < 5e-3);
    for (int i = 0; i < 4096; i += 7) {  // exact at the entries
      const double v = 255.0 * i / 4095;
      CHECK(table.lookup(v).alpha == Approx(correctOpacity(evaluate(tf, v).alpha, ratio)).margin(1e-6));
    }
    CHECK(table.transparentOver(0, 39.9));
    CHECK_FALSE(table.transparentOver(0, 40.5));
  }
}

TEST_CASE("transparency of many ranges at once is never wrongly true, and rarely more cautious", "[render]") {
  TransferFunction tf = ramp(0, 255, 0.8);
  tf.opacity = {{0, 0}, {40, 0}, {41, 0.9}, {200, 0.2}, {220, 0}, {255, 0}};
  struct Case {
    double lo, hi;  // the table's value range
  };
  for (const Case c : {Case{0, 255}, Case{-3.4e38, 3.4e38}, Case{7, 7}}) {
    const TransferTable table(tf, c.lo, c.hi, 1);
    std::vector<float> lo, hi;
    uint64_t state = 99;
    auto uniform = [&] {
      return double((state = state * 6364136223846793005u + 1442695040888963407u) >> 11) / double(1ull << 53);
    };
    for (int i = 0; i < 20000; ++i) {
      const double a = -20 + 300 * uniform(), b = a + 30 * uniform() * uniform();
      const double scale = c.hi - c.lo > 1e30 ? 1e36 : 1;  // spread over the huge range too
      lo.push_back(float(a * scale)), hi.push_back(float(b * scale));
    }
    for (float extreme : {-INFINITY, -3.4e38f, 3.4e38f, INFINITY}) lo.push_back(extreme), hi.push_back(extreme);
    std::vector<char> batch(lo.size());
    table.transparentOver(lo.data(), hi.data(), int(lo.size()), reinterpret_cast<bool*>(batch.data()));
    int agree = 0;
    for (size_t i = 0; i < lo.size(); ++i) {
      const bool one = table.transparentOver(lo[i], hi[i]);
      if (batch[i]) CHECK(one);  // a true is always right
      agree += bool(batch[i]) == one;
    }
    CHECK(agree > 0.98 * double(lo.size()));
  }
}

// The emission-absorption integral of a step along which the value runs linearly from `front` to
// `back`, by midpoint quadrature of the transfer function itself: opacity, and colour as the
// emitted light over the opacity.
static Rgba quadratureStep(const TransferFunction& tf, double front, double back, double length) {
  constexpr int n = 20000;
  double depth = 0, emitted[3] = {0, 0, 0};
  for (int k = 0; k < n; ++k) {
    const Rgba e = evaluate(tf, front + (back - front) * (k + 0.5) / n);
    const double tau = -std::log1p(-double(std::min(e.alpha, 1 - 1e-7f))) * length / n;
    for (int c = 0; c < 3; ++c) emitted[c] += std::exp(-depth - 0.5 * tau) * tau * e.rgb[c];
    depth += tau;
  }
  Rgba out;
  out.alpha = float(-std::expm1(-depth));
  for (int c = 0; c < 3; ++c) out.rgb[c] = depth > 0 ? float(emitted[c] / out.alpha) : 0.0f;
  return out;
}

TEST_CASE("pre-integrated steps follow the transfer function's integral over their values", "[render]") {
  TransferFunction tf = ramp(0, 255, 0.8);
  tf.opacity = {{0, 0}, {40, 0}, {41, 0.9}, {200, 0.2}, {220, 0}, {255, 0}};
  const TransferTable table(tf, 0, 255, 1, true);
  uint64_t state = 7;
  auto uniform = [&] {
    return double((state = state * 6364136223846793005u + 1442695040888963407u) >> 11) / double(1ull << 53);
  };
  double worst = 0, worstColour = 0, worstOpaqueColour = 0;
  for (int i = 0; i < 300; ++i) {
    const double front = 255 * uniform(), back = i % 3 ? 255 * uniform() : std::min(255.0, front + uniform() * 0.01);
    const float length = float(0.01 + 8 * uniform());
    const Rgba exact = quadratureStep(tf, front, back, length), fast = table.integrate(front, back, length);
    worst = std::max(worst, double(std::abs(exact.alpha - fast.alpha)));
    // The colour, to second order in the step's optical depth: within 0.05 where it is < 1.
    double colour = 0;
    for (int c = 0; c < 3; ++c) colour = std::max(colour, double(std::abs(exact.rgb[c] - fast.rgb[c])));
    if (exact.alpha > 1e-3) (exact.alpha < 0.63 ? worstColour : worstOpaqueColour) = std::max(
        exact.alpha < 0.63 ? worstColour : worstOpaqueColour, colour);
    CHECK(fast.alpha == table.integrate(back, front, length).alpha);  // either way along the ray
  }
  INFO("colour " << worstColour << ", optical depth > 1: " << worstOpaqueColour);
  CHECK(worst < 5e-3);  // the table's resolution at the opacity's jump from 40 to 41, as lookup's
  CHECK(worstColour < 5e-3);
  CHECK(worstOpaqueColour < 5e-2);
  // A thin feature between two samples: one step from 0 to 255 crosses the jump at 40.
  CHECK(table.lookup(0).alpha == 0);
  CHECK(table.lookup(255).alpha == 0);
  CHECK(table.integrate(0, 255, 1).alpha > 0.3f);
  // A step of one value is the point sample of that value.
  for (double v : {50.0, 120.3, 210.0})
    CHECK(table.integrate(v, v, 1).alpha == Approx(table.lookup(v).alpha).margin(1e-5));
  // Transparent exactly where transparentOver says so, whatever the length.
  CHECK(table.transparentOver(0, 39.9));
  CHECK(table.integrate(0, 39.9, 1e6f).alpha == 0);
  CHECK(table.integrate(230, 255, 1e6f).alpha == 0);
  CHECK(table.integrate(0, 255, 0).alpha == 0);
}

TEST_CASE("pre-integrated steps stay finite at the extremes", "[render]") {
  TransferFunction opaque = ramp(0, 1, 1);
  opaque.opacity = {{0, 1}, {1, 1}};
  for (const auto& [lo, hi] : {std::pair{0.0, 1.0}, std::pair{-3.4e38, 3.4e38}, std::pair{5.0, 5.0}}) {
    const TransferTable table(opaque, lo, hi, 1, true);
    for (double front : {lo, hi, 0.5 * (lo + hi), double(NAN), double(INFINITY), -double(INFINITY)})
      for (float length : {1e-6f, 1e-3f, 1.0f, 1e6f, INFINITY}) {
        const Rgba s = table.integrate(front, hi, length);
        CHECK(std::isfinite(s.alpha));
        CHECK(s.alpha >= 0);
        CHECK(s.alpha <= 1);
        for (float c : s.rgb) CHECK(std::isfinite(c));
      }
    CHECK(table.integrate(lo, hi, 1e-3f).alpha > 0.99f);  // opaque stays opaque down to small steps
  }
}
