// bench_plot: draws a benchmark's table as a line plot (kept apart from the benchmarks, so that
// OpenImageIO's libraries do not weigh on the memory they measure).
//
// usage: bench_plot TABLE.csv OUT.png TITLE X_LABEL Y_LABEL
// TABLE.csv: a header line, then `series,dashed,x,y` rows (dashed 0 or 1; the series' name may hold
// commas); a series' points are joined in the order they come, series coloured in the order they
// first appear.
#include <array>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include "plot.h"

using namespace topovol::bench;

namespace {

Plot readTable(const std::string& path) {
  static const std::array<std::array<float, 3>, 4> kPalette{{{0.84f, 0.15f, 0.16f}, {0.17f, 0.63f, 0.17f},
                                                             {0.12f, 0.47f, 0.71f}, {0.58f, 0.4f, 0.74f}}};
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot be read");
  Plot plot;
  std::string line;
  std::getline(in, line);  // the header
  for (int row = 2; std::getline(in, line); ++row) {
    // The last three fields are numbers; the label before them may hold commas itself.
    const size_t c3 = line.rfind(','), c2 = c3 == std::string::npos || c3 == 0 ? c3 : line.rfind(',', c3 - 1),
                 c1 = c2 == std::string::npos || c2 == 0 ? c2 : line.rfind(',', c2 - 1);
    if (c1 == std::string::npos || c2 == std::string::npos || c1 == 0)
      throw std::runtime_error(path + ": line " + std::to_string(row) + " is not series,dashed,x,y");
    const std::string label = line.substr(0, c1), dashed = line.substr(c1 + 1, c2 - c1 - 1),
                      x = line.substr(c2 + 1, c3 - c2 - 1), y = line.substr(c3 + 1);
    if (plot.series.empty() || plot.series.back().label != label) {
      const std::array<float, 3> color = kPalette[plot.series.size() % kPalette.size()];
      plot.series.push_back({label, color, dashed == "1", {}});
    }
    plot.series.back().points.push_back({std::stod(x), std::stod(y)});
  }
  return plot;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: bench_plot TABLE.csv OUT.png TITLE X_LABEL Y_LABEL\n");
    return 2;
  }
  try {
    Plot plot = readTable(argv[1]);
    plot.title = argv[3], plot.xLabel = argv[4], plot.yLabel = argv[5];
    writePlot(plot, argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plot: %s\n", e.what());
    return 1;
  }
}
