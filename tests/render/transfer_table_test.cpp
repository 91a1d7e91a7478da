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
