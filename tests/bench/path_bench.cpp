// Path tracer benchmark: bonsai and tooth in path mode (scenes/*_path.json) at their image size.
// Ours: the time a pass (median), the noise after k passes (RMSE against the mean of the run's
// later passes, corrected for that reference's own noise), the passes and time to reach a target
// RMSE, a pass with only one small segment shown against all, and the time a new transfer
// function takes (the medium and the Embree scene remade, as in the window). In the same run,
// Blender's Cycles (CPU, every core) on the scene's export, same camera and lights: its time a sample (from
// two runs' reported render times) and its noise at N samples against its own render at 4N with
// another seed, so the same target's time. With --plot DIR: per scene the noise (as PSNR) by time,
// ours after 1, 2, 4, ... passes and Cycles' at 1, 2, 4, ... samples (from its noise at N falling
// as 1/sqrt(samples), and its start-up), as DIR/<scene>_noise.csv and .png.
//
// usage: path_bench [--data DIR] [--scenes DIR] [--passes R] [--cycles-samples N] [--target RMSE]
//                   [--only NAME] [--no-cycles] [--plot DIR]
#include <cmath>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "bench_util.h"
#include "render/output/output.h"
#include "render/renderer.h"
#include "render/scene/scene_data.h"

using namespace topovol;
using namespace topovol::bench;

namespace {

struct Options {
  std::string data = std::string(TOPOVOL_SHARED_DIR) + "/data";
  std::string scenes = std::string(TOPOVOL_SOURCE_DIR) + "/scenes";
  int passes = 512;        // ours; the noise is measured after 1, 4, 16, 64 of them
  int cyclesSamples = 16;  // Cycles' noisy run; its reference takes 4x as many
  double target = 0.01;    // RMSE of linear radiance, over pixels and channels
  std::string only;
  bool cycles = true;
  std::string plotDir;  // empty: no plot
  std::string self;     // this binary's path (bench_plot lies beside it)
};

double squaredDifference(const Image& a, const Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) sum += double(a.rgb[i] - b.rgb[i]) * double(a.rgb[i] - b.rgb[i]);
  return sum / double(a.rgb.size());
}

// The RMSE against the converged image of a mean of n samples, from its difference with an
// independent mean of m: E[difference^2] = s^2 (1/n + 1/m), of which s^2 / n is the error.
double correctedRmse(double squared, double n, double m) { return std::sqrt(squared * (1 / n) / (1 / n + 1 / m)); }

// How many samples reach `target` where n gave `rmse` (noise falls as 1/sqrt(samples)).
double samplesFor(double rmse, double n, double target) { return n * (rmse / target) * (rmse / target); }

struct NoisePoint {
  double ms = 0, rmse = 0;
};

struct Ours {
  double msPerPass = 0, smallMsPerPass = 0, rmseAt16 = 0;
  double newFunctionMs = 0;  // a transfer function edited in the window: the medium and bricks remade
  std::vector<NoisePoint> noise;  // after 1, 2, 4, ... passes
};

// Each point as a plot row: PSNR of linear radiance against a peak of 1.
void writeNoise(std::ofstream& csv, const std::string& series, bool dashed, const std::vector<NoisePoint>& points) {
  for (const NoisePoint& p : points) csv << series << "," << dashed << "," << p.ms << "," << -20 * std::log10(p.rmse) << "\n";
}

Ours ours(const Options& o, const Scene& scene, const SceneData& data) {
  Ours out;
  {
    Renderer r(data.volume, data.segmentation, scene);
    std::vector<double> ms;
    std::vector<std::pair<int, Image>> checkpoints;
    for (int p = 1; p <= o.passes; ++p) {
      ms.push_back(1e3 * r.renderPass().seconds);
      if ((p & (p - 1)) == 0 && 2 * p <= o.passes) checkpoints.emplace_back(p, r.image());
    }
    out.msPerPass = median(ms);
    const Image all = r.image();
    for (const auto& [k, image] : checkpoints) {
      // The mean of passes k + 1 .. R, independent of the first k.
      Image later = all;
      for (size_t i = 0; i < later.rgb.size(); ++i)
        later.rgb[i] = (float(o.passes) * all.rgb[i] - float(k) * image.rgb[i]) / float(o.passes - k);
      const double rmse = correctedRmse(squaredDifference(image, later), k, o.passes - k);
      if (k == 16) out.rmseAt16 = rmse;
      out.noise.push_back({k * out.msPerPass, rmse});
      if (k == 1 || k == 4 || k == 16 || k == 64) std::printf("  ours   %3d passes: RMSE %.4f (%.0f ms)\n", k, rmse, k * out.msPerPass);
    }
    std::vector<double> change;
    for (int k = 1; k <= 5; ++k) {
      Scene edited = scene;
      for (OpacityPoint& p : edited.defaultTransferFunction.opacity) p.opacity *= 1 - 0.01 * k;
      const auto t0 = Clock::now();
      r.setScene(edited);
      change.push_back(1e3 * since(t0));
    }
    out.newFunctionMs = median(change);
  }
  Scene small = scene;
  const uint32_t keep = smallSegment(data.segmentation, data.volume.voxelCount());
  small.hidden.clear();
  small.groups.clear();
  for (uint32_t s = 0; s < data.segmentation.segments.size(); ++s)
    if (s != keep) small.hidden.push_back(s);
  Renderer r(data.volume, data.segmentation, small);
  std::vector<double> ms;
  for (int p = 0; p < 16; ++p) ms.push_back(1e3 * r.renderPass().seconds);
  out.smallMsPerPass = median(ms);
  return out;
}

// Cycles' reported render time ("Time: MM:SS.ss" on its last line), or -1.
double cyclesRender(const std::string& vdb, const std::string& exr, int samples, int seed) {
  const std::string command = "blender -b --factory-startup --python " + std::string(TOPOVOL_SOURCE_DIR) +
                              "/src/blender/render_vdb.py -- " + vdb + " " + exr + " " + std::to_string(samples) +
                              " 100 " + std::to_string(seed) + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  double seconds = -1;
  char line[1024];
  while (pipe && fgets(line, sizeof line, pipe.get()))
    if (const char* t = std::strstr(line, " Time:")) {
      int minutes = 0;
      double s = 0;
      if (std::sscanf(t, " Time:%d:%lf", &minutes, &s) == 2) seconds = 60 * minutes + s;
    }
  return seconds;
}

// The plot of --plot: ours, and Cycles' (`theirs`: a label and points) if it ran.
void writeNoisePlot(const Options& o, const std::string& name, const Scene& scene, const std::vector<NoisePoint>& ours,
                    const std::pair<std::string, std::vector<NoisePoint>>& theirs) {
  if (o.plotDir.empty()) return;
  const std::string csvPath = o.plotDir + "/" + name + "_noise.csv", pngPath = o.plotDir + "/" + name + "_noise.png";
  std::ofstream csv(csvPath);
  csv << "series,dashed,time_ms,psnr_db\n";
  writeNoise(csv, "ours, 1, 2, 4, ... passes", false, ours);
  writeNoise(csv, theirs.first, true, theirs.second);
  csv.close();
  if (!csv) throw std::runtime_error(csvPath + ": not written");
  drawPlot(o.self, csvPath, pngPath,
           name + " " + std::to_string(scene.render.width) + "x" + std::to_string(scene.render.height) +
               ", path-traced: noise by time (PSNR of linear radiance)",
           "time (ms, 2 threads; Cycles with its start-up)", "PSNR (dB)");
  std::printf("  plot: %s\n", pngPath.c_str());
}

void benchScene(const Options& o, const std::string& name) {
  Scene scene = loadScene(o.scenes + "/" + name + ".json", {o.data});
  const SceneData data = prepareScene(scene);
  completeScene(scene, data);
  std::printf("%s: %dx%d, %zu segments\n", name.c_str(), scene.render.width, scene.render.height,
              data.segmentation.segments.size());
  const Ours us = ours(o, scene, data);
  const double ourPasses = samplesFor(us.rmseAt16, 16, o.target);
  const double ourSeconds = ourPasses * us.msPerPass / 1e3;
  std::printf("  ours   %.1f ms a pass; RMSE %.3f in %.0f passes, %.1f s; one small segment %.1f ms a pass (%.1fx cheaper); "
              "a new transfer function %.0f ms\n",
              us.msPerPass, o.target, ourPasses, ourSeconds, us.smallMsPerPass, us.msPerPass / us.smallMsPerPass,
              us.newFunctionMs);
  if (!o.cycles) return writeNoisePlot(o, name, scene, us.noise, {});
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string vdb = dir + "/topovol_path_bench.vdb";
  exportVdb(scene, data, vdb, {});
  const int n = o.cyclesSamples;
  const double tn = cyclesRender(vdb, dir + "/topovol_cycles_n.exr", n, 1);
  const double tref = cyclesRender(vdb, dir + "/topovol_cycles_ref.exr", 4 * n, 2);
  if (tn < 0 || tref < 0) {
    std::printf("  cycles: failed to render (is blender installed?)\n");
    return;
  }
  const double perSample = (tref - tn) / (3 * n);
  const Image noisy = readLinearImage(dir + "/topovol_cycles_n.exr"), reference = readLinearImage(dir + "/topovol_cycles_ref.exr");
  const double rmse = correctedRmse(squaredDifference(noisy, reference), n, 4 * n);
  const double cyclesSamplesNeeded = samplesFor(rmse, n, o.target);
  const double cyclesSeconds = (tn - n * perSample) + cyclesSamplesNeeded * perSample;
  std::printf("  cycles %.1f ms a sample (%d and %d samples in %.1f and %.1f s); RMSE %.4f at %d; RMSE %.3f in %.0f "
              "samples, %.1f s\n",
              1e3 * perSample, n, 4 * n, tn, tref, rmse, n, o.target, cyclesSamplesNeeded, cyclesSeconds);
  std::printf("  at RMSE %.3f: ours %.1f s, Cycles %.1f s: %.1fx faster\n", o.target, ourSeconds, cyclesSeconds,
              cyclesSeconds / ourSeconds);
  std::filesystem::remove(vdb);
  std::vector<NoisePoint> theirs;
  for (double samples = 1; samples <= 4 * cyclesSamplesNeeded || samples <= 4 * n; samples *= 2)
    theirs.push_back({1e3 * ((tn - n * perSample) + samples * perSample), rmse * std::sqrt(n / samples)});
  writeNoisePlot(o, name, scene, us.noise,
                 {"Cycles, 1, 2, 4, ... samples", theirs});
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.self = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&] { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (a == "--data") o.data = next();
    else if (a == "--scenes") o.scenes = next();
    else if (a == "--passes") o.passes = std::max(65, std::atoi(next().c_str()));
    else if (a == "--cycles-samples") o.cyclesSamples = std::max(1, std::atoi(next().c_str()));
    else if (a == "--target") o.target = std::atof(next().c_str());
    else if (a == "--only") o.only = next();
    else if (a == "--no-cycles") o.cycles = false;
    else if (a == "--plot") o.plotDir = next();
    else {
      std::fprintf(stderr, "usage: path_bench [--data DIR] [--scenes DIR] [--passes R] [--cycles-samples N] "
                           "[--target RMSE] [--only NAME] [--no-cycles] [--plot DIR]\n");
      return 2;
    }
  }
  for (const std::string name : {"bonsai_path", "tooth_path"})
    if (o.only.empty() || o.only == name) benchScene(o, name);
  return 0;
}
