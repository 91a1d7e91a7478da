// The plots' ticks: evenly spaced at 1, 2 or 5 times a power of ten, inside the range, at most as
// many as asked, and labelled briefly.
#include "ui/plot_axes.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace topovol;

TEST_CASE("ticks fall at 1-2-5 steps inside the range", "[ui]") {
  CHECK(niceTicks(0, 1, 6) == std::vector<double>{0, 0.2, 0.4, 0.6000000000000001, 0.8, 1});
  CHECK(niceTicks(0, 255, 6) == std::vector<double>{0, 50, 100, 150, 200, 250});
  CHECK(niceTicks(-3, 7, 3) == std::vector<double>{0, 5});
  CHECK(niceTicks(-250, -0.5, 2) == std::vector<double>{-200, -100});
  for (const auto& [lo, hi, most] : {std::tuple{0.0, 1e-7, 5}, std::tuple{-1e300, 1e300, 4}, std::tuple{17.3, 17.9, 8},
                                     std::tuple{-250.0, -0.5, 2}, std::tuple{1e6, 3.2e9, 10}}) {
    INFO(lo << " .. " << hi << ", at most " << most);
    const std::vector<double> t = niceTicks(lo, hi, most);
    REQUIRE(!t.empty());
    CHECK(int(t.size()) <= most);
    for (double v : t) CHECK((v >= lo - 1e-9 * std::abs(lo) && v <= hi + 1e-9 * std::abs(hi)));
    if (t.size() >= 2) {
      const double step = t[1] - t[0], mantissa = step / std::pow(10.0, std::floor(std::log10(step)));
      CHECK((std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9));
      for (size_t i = 1; i < t.size(); ++i) CHECK(t[i] - t[i - 1] == Approx(step).epsilon(1e-9));
    }
  }
  CHECK(niceTicks(5, 5, 4) == std::vector<double>{5});
  CHECK(niceTicks(0, INFINITY, 4) == std::vector<double>{0});
  CHECK(decadeTicks(2500) == std::vector<double>{1, 10, 100, 1000, 10000});
  CHECK(tickLabel(0.25) == "0.25");
  CHECK(tickLabel(12500) == "1.25e+04");
  CHECK(tickLabel(0.6000000000000001) == "0.6");
}
