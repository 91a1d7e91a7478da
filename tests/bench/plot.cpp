// The benchmarks' line plot, drawn with OpenImageIO's ImageBufAlgo (lines, boxes, text).
#include "plot.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "render/output/image_file.h"
#include "ui/plot_axes.h"

namespace topovol::bench {

namespace {

using Color = std::array<float, 3>;
constexpr const char* kFont = "DejaVuSans";
constexpr Color kInk{0.1f, 0.1f, 0.1f}, kGrid{0.88f, 0.88f, 0.88f}, kPaper{1, 1, 1};

// The plot area within the image and the data ranges it maps (x in decades).
struct Frame {
  int left = 90, right = 0, top = 60, bottom = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // log10 of x; y
  int px(double x) const { return left + int(std::lround((std::log10(x) - x0) / (x1 - x0) * (right - left))); }
  int py(double y) const { return bottom - int(std::lround((y - y0) / (y1 - y0) * (bottom - top))); }
};

// The 1-2-5 step of the window's plot ticks for about six ticks over [lo, hi] (1 for a flat range).
double tickStep(double lo, double hi) {
  const std::vector<double> ticks = niceTicks(lo, hi, 7);
  return ticks.size() >= 2 ? ticks[1] - ticks[0] : 1;
}

class Canvas {
 public:
  Canvas(int width, int height) : buf_(OIIO::ImageSpec(width, height, 3, OIIO::TypeDesc::UINT8)) {
    OIIO::ImageBufAlgo::fill(buf_, kPaper);
  }
  void line(int xa, int ya, int xb, int yb, const Color& c, int thickness = 1, bool dashed = false) {
    const double length = std::hypot(xb - xa, yb - ya);
    const double on = dashed ? 9 : length, period = dashed ? 15 : length + 1;
    for (double s = 0; s < length || s == 0; s += period) {  // one piece per dash
      const double e = std::min(length, s + on), fa = length > 0 ? s / length : 0, fb = length > 0 ? e / length : 0;
      const int x1 = int(std::lround(xa + fa * (xb - xa))), y1 = int(std::lround(ya + fa * (yb - ya)));
      const int x2 = int(std::lround(xa + fb * (xb - xa))), y2 = int(std::lround(ya + fb * (yb - ya)));
      for (int t = 0; t < thickness; ++t) OIIO::ImageBufAlgo::render_line(buf_, x1, y1 + t, x2, y2 + t, c);
      if (length == 0) break;
    }
  }
  void box(int x, int y, int half, const Color& c) {
    OIIO::ImageBufAlgo::render_box(buf_, x - half, y - half, x + half, y + half, c, true);
  }
  void text(int x, int y, const std::string& s, int size, const Color& c,
            OIIO::ImageBufAlgo::TextAlignX align = OIIO::ImageBufAlgo::TextAlignX::Left) {
    if (!OIIO::ImageBufAlgo::render_text(buf_, x, y, s, size, kFont, c, align))
      throw std::runtime_error("plot: cannot draw text with the font " + std::string(kFont) +
                               " (install fonts-dejavu-core): " + buf_.geterror());
  }
  std::vector<uint8_t> bytes() const {
    std::vector<uint8_t> out(size_t(buf_.spec().width) * buf_.spec().height * 3);
    buf_.get_pixels(buf_.roi(), OIIO::TypeDesc::UINT8, out.data());
    return out;
  }

 private:
  OIIO::ImageBuf buf_;
};

// Points a log-x plot can show: x > 0, both finite (an infinite PSNR, identical images, is left out).
bool plottable(double x, double y) { return x > 0 && std::isfinite(x) && std::isfinite(y); }

// Data ranges padded to whole decades (x) and tick steps (y).
Frame frameFor(const Plot& plot, int width, int height) {
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const PlotSeries& s : plot.series)
    for (const auto& [x, y] : s.points)
      if (plottable(x, y))
        xmin = std::min(xmin, x), xmax = std::max(xmax, x), ymin = std::min(ymin, y), ymax = std::max(ymax, y);
  if (!(xmin <= xmax)) throw std::runtime_error("plot: no finite points");
  Frame f;
  f.right = width - 250;  // the legend's column
  f.bottom = height - 60;
  f.x0 = std::floor(std::log10(xmin));
  f.x1 = std::max(f.x0 + 1, std::ceil(std::log10(xmax)));
  const double step = tickStep(ymin, ymax);
  f.y0 = std::floor(ymin / step) * step;
  f.y1 = std::max(f.y0 + step, std::ceil(ymax / step) * step);
  return f;
}

void drawAxes(Canvas& c, const Frame& f, const Plot& plot) {
  using Align = OIIO::ImageBufAlgo::TextAlignX;
  for (int k = int(f.x0); k <= int(f.x1); ++k)
    for (double m : {1.0, 2.0, 5.0}) {
      const double x = m * std::pow(10.0, k);
      if (std::log10(x) > f.x1 + 1e-9) break;
      const int px = f.px(x);
      c.line(px, f.top, px, f.bottom, kGrid);
      c.text(px, f.bottom + 20, tickLabel(x), 13, kInk, Align::Center);
    }
  for (double y : niceTicks(f.y0, f.y1, 8)) {
    const int py = f.py(y);
    c.line(f.left, py, f.right, py, kGrid);
    c.text(f.left - 8, py + 5, tickLabel(y), 13, kInk, Align::Right);
  }
  c.line(f.left, f.bottom, f.right, f.bottom, kInk);
  c.line(f.left, f.top, f.left, f.bottom, kInk);
  c.text((f.left + f.right) / 2, f.bottom + 45, plot.xLabel, 15, kInk, Align::Center);
  c.text(f.left - 60, f.top - 15, plot.yLabel, 15, kInk);
  c.text(f.left, 28, plot.title, 17, kInk);
}

}  // namespace

void writePlot(const Plot& plot, const std::string& path, int width, int height) {
  const Frame f = frameFor(plot, width, height);
  Canvas c(width, height);
  drawAxes(c, f, plot);
  int legendY = f.top + 10;
  for (const PlotSeries& s : plot.series) {
    std::vector<std::array<int, 2>> at;
    for (const auto& [x, y] : s.points)
      if (plottable(x, y)) at.push_back({f.px(x), f.py(y)});
    for (size_t i = 1; i < at.size(); ++i) c.line(at[i - 1][0], at[i - 1][1], at[i][0], at[i][1], s.color, 2, s.dashed);
    for (const auto& [x, y] : at) c.box(x, y, 3, s.color);
    const int lx = f.right + 20;
    c.line(lx, legendY, lx + 36, legendY, s.color, 2, s.dashed);
    c.box(lx + 18, legendY, 3, s.color);
    c.text(lx + 46, legendY + 5, s.label, 13, kInk);
    legendY += 22;
  }
  writeSrgbBytes(width, height, c.bytes(), path);
}

}  // namespace topovol::bench
