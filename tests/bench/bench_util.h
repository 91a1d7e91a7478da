// Shared by the benchmarks: wall time, peak memory, medians and the "one small segment".
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "topology/topology.h"

namespace topovol::bench {

using Clock = std::chrono::steady_clock;

inline double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Peak resident memory since the last reset, in MiB (Linux: VmHWM, reset through clear_refs).
inline void resetPeakMemory() { std::ofstream("/proc/self/clear_refs") << "5"; }
// A line of /proc/self/status ("VmHWM", the peak resident memory; "VmRSS", the current), in MiB.
inline double statusMiB(const std::string& key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind(key + ":", 0) == 0) return std::stod(line.substr(key.size() + 1)) / 1024.0;
  return 0;
}
inline double peakMemoryMiB() { return statusMiB("VmHWM"); }

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// The smallest segment with at least 0.1 % of the voxels (and 1000): "one small segment".
inline uint32_t smallSegment(const Segmentation& seg, int64_t voxels) {
  const int64_t floor = std::max<int64_t>(1000, voxels / 1000);
  int64_t best = -1;
  for (uint32_t s = 0; s < seg.segments.size(); ++s) {
    const int64_t n = seg.segments[s].stats.voxelCount;
    if (n >= floor && (best < 0 || n < seg.segments[best].stats.voxelCount)) best = s;
  }
  return uint32_t(std::max<int64_t>(best, 0));
}

// Draws `csv` (series,dashed,x,y rows) as `png` through bench_plot, the tool beside the benchmark
// `self` (so that OpenImageIO's libraries are not loaded in the benchmark). Throws if it fails.
inline void drawPlot(const std::string& self, const std::string& csv, const std::string& png, const std::string& title,
                     const std::string& xLabel, const std::string& yLabel) {
  const std::string command = "'" + (std::filesystem::path(self).parent_path() / "bench_plot").string() + "' '" + csv +
                              "' '" + png + "' '" + title + "' '" + xLabel + "' '" + yLabel + "'";
  if (std::system(command.c_str()) != 0) throw std::runtime_error("the plot was not written: " + command);
}

}  // namespace topovol::bench
