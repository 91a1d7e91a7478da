// Topology benchmark: per volume, the time of each stage of a contour tree with segmentation,
// re-simplification at ten thresholds, and peak memory, at 1 and 2 threads; medians of several
// runs. Then each sweep alone (a join or split tree, in slabs on every thread). A std::stable_sort of the same vertices is timed in the same run as a baseline for the sort.
// With --mesh both, each volume's trees on TTK's triangulation and on the trilinear interpolant's
// mesh are timed in alternation, run by run, so that the two are compared under the same load.
#include <malloc.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include <tbb/global_control.h>

#include "bench_util.h"
#include "topology/base/large_vector.h"
#include "topology/input/generate.h"
#include "topology/input/raw_io.h"
#include "topology/merge_tree.h"
#include "topology/topology.h"

using namespace topovol;
using namespace topovol::bench;

namespace {

struct Figures {
  std::vector<double> load, sort, saddles, join, split, merge, build, pruning, segment, total, resimplify,
      resimplifyMax, peak, stdSort, joinAlone, splitAlone;
  std::size_t saddleCount = 0;
  std::vector<std::pair<std::string, double>> stageBytes;  // the last run's peak by stage, bytes a voxel beyond the input
};

double stdSortSeconds(const Volume& v) {
  std::vector<int32_t> ids(v.voxelCount());
  std::iota(ids.begin(), ids.end(), 0);
  const auto t = Clock::now();
  visitValues(v, [&](const auto* values) {
    std::stable_sort(ids.begin(), ids.end(), [values](int32_t a, int32_t b) { return values[a] < values[b]; });
  });
  return since(t);
}

void runOnce(const std::function<Volume()>& load, MeshConvention mesh, Figures& f, bool baseline) {
  releaseCachedBlocks();  // blocks kept from the previous run would count as this run's memory
  malloc_trim(0);
  resetPeakMemory();
  auto t = Clock::now();
  const Volume v = load();
  f.load.push_back(since(t));
  // Each stage's peak as the next begins: resident memory beyond what the loaded input holds.
  const double loaded = statusMiB("VmRSS");
  std::string stage = "start";
  f.stageBytes.clear();
  auto endStage = [&](const std::string& next) {
    f.stageBytes.push_back({stage, (peakMemoryMiB() - loaded) * 1048576.0 / double(v.voxelCount())});
    resetPeakMemory();
    stage = next;
  };
  Progress progress;
  progress.setStageListener(endStage);
  t = Clock::now();
  const Topology topo = computeTopology(v, TreeType::Contour, mesh, progress);
  endStage("segmentation");
  const Segmentation s = segmentAtThreshold(topo.tree, topo.pruning, 0.0);
  const double total = since(t);
  endStage("");
  f.stageBytes.erase(f.stageBytes.begin());  // "start": nothing ran
  f.sort.push_back(topo.times.sort);
  f.saddles.push_back(topo.times.saddles);
  f.saddleCount = topo.saddles.size();
  f.join.push_back(topo.times.join);
  f.split.push_back(topo.times.split);
  f.merge.push_back(topo.times.merge);
  f.build.push_back(topo.times.build);
  f.pruning.push_back(topo.times.pruning);
  f.total.push_back(total);
  // Re-simplification: ten thresholds from 0.1% to 50% of the range, with per-voxel labels.
  std::vector<double> times;
  for (int k = 0; k < 10; ++k) {
    const double fraction = 0.001 * std::pow(500.0, k / 9.0);
    t = Clock::now();
    const Segmentation r = segmentAtThreshold(topo.tree, topo.pruning, absoluteThreshold(topo, fraction));
    times.push_back(since(t));
  }
  f.segment.push_back(times.front());
  f.resimplify.push_back(median(times));
  f.resimplifyMax.push_back(*std::max_element(times.begin(), times.end()));
  f.peak.push_back(peakMemoryMiB());
  if (mesh == MeshConvention::Freudenthal) {
    const VertexOrder order = sortVertices(v);
    for (TreeType direction : {TreeType::Join, TreeType::Split}) {
      t = Clock::now();
      sweepMergeTree(v, order, direction);
      (direction == TreeType::Join ? f.joinAlone : f.splitAlone).push_back(since(t));
    }
  }
  if (baseline) f.stdSort.push_back(stdSortSeconds(v));
}

std::string format(double x, const char* how = "%.3f") {
  char text[32];
  std::snprintf(text, sizeof text, how, x);
  return text;
}

void report(const std::string& name, int64_t voxels, int threads, MeshConvention mesh, const Figures& f) {
  std::printf(
      "| %s | %.1fM | %d | %s | %.3f | %.3f | %.3f (%.2fM) | %.3f | %.3f | %.3f | %.3f | %.3f | **%.3f** | %.1f / %.1f "
      "| %.0f | %s |",
      name.c_str(), voxels / 1e6, threads, std::string(meshConventionName(mesh)).c_str(), median(f.load),
      median(f.sort), median(f.saddles), f.saddleCount / 1e6, median(f.join), median(f.split), median(f.merge),
      median(f.build), median(f.pruning), median(f.total), median(f.resimplify) * 1e3, median(f.resimplifyMax) * 1e3,
      median(f.peak), f.joinAlone.empty() ? "-" : (format(median(f.joinAlone)) + " / " + format(median(f.splitAlone))).c_str());
  if (!f.stdSort.empty()) std::printf(" %.3f |", median(f.stdSort));
  std::printf("\n");
  std::fflush(stdout);
}

constexpr const char* kUsage =
    "usage: topology_bench [--data DIR] [--runs N] [--sizes 128,256,384] [--only NAME]\n"
    "                      [--mesh freudenthal|trilinear|both]\n";

}  // namespace

int main(int argc, char** argv) {
  std::string data = std::string(TOPOVOL_SHARED_DIR) + "/data", only;
  int runs = 3;
  std::vector<int> sizes{128, 256, 384};
  std::vector<MeshConvention> meshes{MeshConvention::Freudenthal};
  for (int i = 1; i < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (i + 1 == argc) {
      std::fprintf(stderr, "%s needs a value\n%s", key.c_str(), kUsage);
      return 2;
    }
    const std::string value = argv[i + 1];
    if (key == "--data")
      data = value;
    else if (key == "--runs")
      runs = std::stoi(value);
    else if (key == "--only")
      only = value;
    else if (key == "--mesh") {
      meshes.clear();
      for (MeshConvention m : {MeshConvention::Freudenthal, MeshConvention::Trilinear})
        if (value == "both" || value == meshConventionName(m)) meshes.push_back(m);
      if (meshes.empty()) {
        std::fprintf(stderr, "--mesh: freudenthal, trilinear or both\n");
        return 2;
      }
    } else if (key == "--sizes") {
      sizes.clear();
      for (std::size_t p = 0; p < value.size();) {
        const std::size_t q = value.find(',', p);
        sizes.push_back(std::stoi(value.substr(p, q - p)));
        p = q == std::string::npos ? value.size() : q + 1;
      }
    } else {
      std::fprintf(stderr, "unknown option %s\n%s", key.c_str(), kUsage);
      return 2;
    }
  }
  std::vector<std::pair<std::string, std::function<Volume()>>> inputs;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(data))
    if (e.path().extension() == ".raw") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  for (const auto& path : files)
    inputs.push_back({std::filesystem::path(path).stem().string(), [path] { return readRawVolume(path); }});
  for (int size : sizes) {
    GenerateRecipe r;
    r.name = "gaussians";
    r.dims = {size, size, size};
    r.type = ScalarType::Float32;
    r.count = 24;
    r.noise = 0.02;
    inputs.push_back({"gaussians+noise_" + std::to_string(size) + "^3_float32", [r] { return generateVolume(r); }});
  }

  std::printf("contour tree + segmentation, median of %d runs; seconds unless stated\n\n", runs);
  std::printf(
      "| volume | voxels | threads | mesh | load | sort | saddles (count) | join | split | merge | arcs | pruning "
      "| total (no load) | re-simplify median / max ms | peak MiB | join / split alone | std::stable_sort |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> stagePeaks;
  for (const auto& [name, load] : inputs) {
    if (!only.empty() && name.find(only) == std::string::npos) continue;
    for (int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      std::vector<Figures> f(meshes.size());
      for (int run = 0; run < runs; ++run)
        for (std::size_t m = 0; m < meshes.size(); ++m)
          runOnce(load, meshes[m], f[m], threads == 1 && run == 0 && m == 0);
      const Volume probe = load();
      for (std::size_t m = 0; m < meshes.size(); ++m) {
        report(name, probe.voxelCount(), threads, meshes[m], f[m]);
        std::string line = name + ", " + std::to_string(threads) + " threads, " + std::string(meshConventionName(meshes[m])) + ":";
        for (const auto& [stageName, bytes] : f[m].stageBytes) line += " " + stageName + " " + format(bytes, "%.1f") + ",";
        stagePeaks.push_back(line.substr(0, line.size() - 1));
      }
    }
  }
  std::printf("\npeak resident memory by stage, bytes a voxel beyond the loaded input (the last run; freed\n"
              "large blocks stay cached for the next stage and count):\n");
  for (const std::string& line : stagePeaks) std::printf("- %s\n", line.c_str());
  return 0;
}
