// A line plot for the benchmarks' figures (error against time): series of points over a
// logarithmic x axis and a linear y axis, with ticks, labels and a legend, written as a PNG.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace topovol::bench {

struct PlotSeries {
  std::string label;
  std::array<float, 3> color{0, 0, 0};  // sRGB in [0, 1]
  bool dashed = false;
  std::vector<std::array<double, 2>> points;  // x > 0, y; joined in this order
};

struct Plot {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
};

// Draws the plot into a width x height image and writes it to `path` (.png; a temporary file
// renamed into place). Throws std::runtime_error if there is nothing to plot or no font for the
// labels (the set-up installs DejaVu Sans, fonts-dejavu-core).
void writePlot(const Plot& plot, const std::string& path, int width = 960, int height = 600);

}  // namespace topovol::bench
