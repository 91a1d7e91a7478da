// Renderer benchmark. Per volume (tooth, bonsai, aneurism from the shared data, with their bundled
// scenes) and image size: the preview pass, one full pass at one sample per voxel (median of
// several), samples per second, and the same with Embree's skipping off, with all segments shown
// and with one small segment shown (and the time to switch to it); VTK's CPU ray caster on the
// same view in the same run. With
// --accuracy instead: the speed/accuracy table, steps x passes x boundary rules x classifications
// (point, pre-integrated) against a reference (point samples, exact boundaries, step 1/16, 256
// passes), the time each needs to reach a PSNR, and a PNG plot of each one's best PSNR by time. With
// --boundaries instead: for nucleon and tooth, a pass with exact boundaries against one with voxel
// boundaries (interleaved, medians), and the error of each against exact boundaries at step 1/16.
// With --shipped instead: tooth, bonsai and aneurism as their scenes ship (shaded, exact
// boundaries) and in the favourable set-up, against VTK shaded and unshaded, interleaved rounds.
//
// usage: render_bench [--data DIR] [--scenes DIR] [--runs N] [--sizes 512,1024] [--only NAME]
//                     [--vtk SCRIPT] [--accuracy] [--accuracy-size N] [--reference-passes N] [--plot PNG]
//                     [--boundaries] [--shipped] [--simd TARGET|none]
// (--simd: the instruction set of the marcher's SIMD batches, as simdTargets() names them, or none:
// the per-sample loop alone; default the best. --shipped also times the per-sample loop alone.)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_util.h"
#include "render/renderer.h"
#include "render/scene/scene_data.h"
#include "render/scene/transfer_function.h"

using namespace topovol;
using namespace topovol::bench;

namespace {

struct Options {
  std::string data = std::string(TOPOVOL_SHARED_DIR) + "/data";
  std::string scenes = std::string(TOPOVOL_SOURCE_DIR) + "/scenes";
  std::string vtkScript;
  int runs = 5;
  std::vector<int> sizes{512, 1024};
  std::string only;
  bool accuracy = false;
  int accuracySize = 256;
  int referencePasses = 256;
  std::string plot;  // the accuracy table's plot; default <scene>_speed_accuracy.png
  std::string self;  // this binary's path (bench_plot lies beside it)
  bool boundaries = false;
  bool shipped = false;
  std::string simd;  // "" the best target, "none" no SIMD batches
};

struct PassFigures {
  double ms = 0, samplesPerSecond = 0;
};

// Median of `runs` full passes (and of the samples per second they reach).
PassFigures timePasses(Renderer& r, int runs) {
  std::vector<double> ms, rate;
  for (int i = 0; i < runs; ++i) {
    const PassStats s = r.renderPass();
    ms.push_back(1e3 * s.seconds);
    rate.push_back(double(s.samples) / s.seconds);
  }
  return {median(ms), median(rate)};
}

double medianPreviewMs(Renderer& r, int runs) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) ms.push_back(1e3 * r.renderPreview().seconds);
  return median(ms);
}

// The median time of Renderer::setScene switching from `from` to `to` (as hiding a segment in the
// window does), each switch timed after one back.
double medianSwitchMs(Renderer& r, const Scene& from, const Scene& to, int runs) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    r.setScene(from);
    const auto start = Clock::now();
    r.setScene(to);
    ms.push_back(1e3 * since(start));
  }
  return median(ms);
}

// Runs VTK's ray caster on the view `r` shows, through the Python script; -1 if it failed.
double vtkSeconds(const Options& o, const Scene& scene, const Volume& v, const Camera& camera, int size, int runs) {
  if (o.vtkScript.empty() || v.type != ScalarType::UInt8 || scene.volume.path.empty()) return -1;
  const std::string job = (std::filesystem::temp_directory_path() / "topovol_vtk_job.json").string();
  {
    std::ofstream f(job);
    auto vec = [](const auto& a) {
      return "[" + std::to_string(a[0]) + "," + std::to_string(a[1]) + "," + std::to_string(a[2]) + "]";
    };
    f << "{\"raw\": \"" << scene.volume.path << "\", \"dims\": " << vec(v.dims) << ", \"spacing\": " << vec(v.spacing)
      << ", \"eye\": " << vec(camera.eye) << ", \"target\": " << vec(camera.target) << ", \"up\": " << vec(camera.up)
      << ", \"fov\": " << camera.fovDegrees << ", \"size\": " << size
      << ", \"step\": " << scene.render.step * v.spacing[0] << ", \"runs\": " << runs << ", \"opacity\": [";
    const Light& l = scene.render.light;
    const TransferFunction& tf = scene.defaultTransferFunction;
    for (size_t i = 0; i < tf.opacity.size(); ++i)
      f << (i ? "," : "") << "[" << tf.opacity[i].value << "," << tf.opacity[i].opacity << "]";
    f << "], \"color\": [";
    for (size_t i = 0; i < tf.color.size(); ++i)
      f << (i ? "," : "") << "[" << tf.color[i].value << "," << tf.color[i].srgb[0] << "," << tf.color[i].srgb[1] << ","
        << tf.color[i].srgb[2] << "]";
    f << "], \"shade\": " << (scene.render.shading ? "true" : "false") << ", \"light\": " << vec(l.direction)
      << ", \"ambient\": " << l.ambient << ", \"diffuse\": " << l.diffuse << ", \"specular\": " << l.specular
      << ", \"shininess\": " << l.shininess << "}\n";
  }
  const std::string command =
      "xvfb-run -a -s '-screen 0 1280x1280x24' /usr/bin/python3 " + o.vtkScript + " " + job + " 2>/dev/null";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  double seconds = -1;
  char line[256];
  while (pipe && fgets(line, sizeof line, pipe.get()))
    if (std::strncmp(line, "vtk_seconds ", 12) == 0) seconds = std::atof(line + 12);
  static bool told = false;  // once a run
  if (seconds < 0 && !told) {
    std::fprintf(stderr, "render_bench: %s gave no time (python3-vtk9 and xvfb installed?): VTK columns left out\n",
                 o.vtkScript.c_str());
    told = true;
  }
  return seconds;
}

void speedTable(const Options& o, const std::string& name) {
  Scene scene = loadScene(o.scenes + "/" + name + ".json", {o.data});
  scene.render.boundary = RenderSettings::Boundary::Voxel;  // as VTK: a sample's class costs nothing
  scene.render.step = 1;                                    // one sample per voxel, as VTK's frame
  scene.render.shading = false;
  scene.hidden.clear();  // every segment shown, with the default transfer function, as VTK's
  scene.groups.clear();
  resetPeakMemory();
  auto start = Clock::now();
  const SceneData data = prepareScene(scene);
  const double topologySeconds = since(start);
  const uint32_t small = smallSegment(data.segmentation, data.volume.voxelCount());
  for (int size : o.sizes) {
    scene.render.width = scene.render.height = size;
    RendererOptions all;
    all.allSegments = true;
    start = Clock::now();
    Renderer r(data.volume, data.segmentation, scene, all);
    const double buildSeconds = since(start);
    const double previewMs = medianPreviewMs(r, o.runs);
    const PassFigures shown = timePasses(r, o.runs);
    Scene s = scene;
    s.render.skipping = false;
    r.setScene(s);
    const PassFigures shownNoSkip = timePasses(r, o.runs);
    Scene one = scene;
    for (uint32_t id = 0; id < data.segmentation.segments.size(); ++id)
      if (id != small) one.hidden.push_back(id);
    const double switchMs = medianSwitchMs(r, scene, one, o.runs);
    const PassFigures oneShown = timePasses(r, o.runs);
    one.render.skipping = false;
    r.setScene(one);
    const PassFigures oneNoSkip = timePasses(r, o.runs);
    const double vtk = vtkSeconds(o, scene, data.volume, r.camera(), size, o.runs);
    const RenderMemory m = r.memory();
    std::printf(
        "%-9s %5d  %6zu seg  topo %5.2f s  build %5.2f s  preview %6.1f ms  pass %7.1f ms (%5.1f Ms/s)  "
        "no-skip %7.1f ms  | one segment (%lld vox, switch %.1f ms): %6.1f ms, no-skip %7.1f ms (%4.1fx)  | "
        "VTK %s  | "
        "grids %.0f MiB, bricks %.0f MiB, peak %.0f MiB\n",
        name.c_str(), size, data.segmentation.segments.size(), topologySeconds, buildSeconds, previewMs, shown.ms,
        shown.samplesPerSecond / 1e6, shownNoSkip.ms, (long long)data.segmentation.segments[small].stats.voxelCount,
        switchMs, oneShown.ms, oneNoSkip.ms, oneNoSkip.ms / oneShown.ms,
        vtk < 0 ? "n/a"
                : (std::to_string(int(std::lround(vtk * 1e3))) + " ms, ours " +
                   std::to_string(vtk * 1e3 / shown.ms).substr(0, 4) + "x faster")
                      .c_str(),
        double(m.grids) / (1 << 20), double(m.bricks) / (1 << 20), peakMemoryMiB());
    std::fflush(stdout);
  }
}

// The bundled scene as a user gets it (its step, shading, boundary rule, groups and hidden
// segments, every segment built as in the window) against VTK's shaded frame on the same view
// and step, beside the favourable set-up (one sample per voxel, unshaded, the voxel rule, every
// segment shown with the default transfer function) against VTK unshaded. VTK draws the default
// transfer function in both: it has no segments to hide or group. Rounds interleaved, medians.
void shippedTable(const Options& o, const std::string& name) {
  Scene shipped = loadScene(o.scenes + "/" + name + ".json", {o.data});
  shipped.render.width = shipped.render.height = o.sizes.front();
  const SceneData data = prepareScene(shipped);
  Scene favourable = shipped;
  favourable.render.boundary = RenderSettings::Boundary::Voxel;
  favourable.render.step = 1;
  favourable.render.shading = false;
  favourable.hidden.clear();
  favourable.groups.clear();
  RendererOptions all;
  all.allSegments = true;
  Renderer r(data.volume, data.segmentation, shipped, all);
  constexpr int kPassesARound = 3;
  std::vector<double> oursShipped, vtkShaded, oursFavourable, vtkUnshaded, rateShipped, rateFavourable;
  std::vector<double> loopShipped, loopFavourable;  // the per-sample loop alone (no SIMD batches)
  for (int round = 0; round < o.runs; ++round) {
    r.setScene(shipped);
    setSimdTarget("none");
    loopShipped.push_back(timePasses(r, kPassesARound).ms);
    setSimdTarget(o.simd);
    const PassFigures a = timePasses(r, kPassesARound);
    oursShipped.push_back(a.ms), rateShipped.push_back(a.samplesPerSecond);
    vtkShaded.push_back(1e3 * vtkSeconds(o, shipped, data.volume, r.camera(), o.sizes.front(), kPassesARound));
    r.setScene(favourable);
    setSimdTarget("none");
    loopFavourable.push_back(timePasses(r, kPassesARound).ms);
    setSimdTarget(o.simd);
    const PassFigures b = timePasses(r, kPassesARound);
    oursFavourable.push_back(b.ms), rateFavourable.push_back(b.samplesPerSecond);
    vtkUnshaded.push_back(1e3 * vtkSeconds(o, favourable, data.volume, r.camera(), o.sizes.front(), kPassesARound));
  }
  auto ratios = [](const std::vector<double>& vtk, const std::vector<double>& ours) {  // "median (each round)"
    std::vector<double> each;
    for (size_t i = 0; i < vtk.size(); ++i) each.push_back(vtk[i] / ours[i]);
    char text[32];
    std::snprintf(text, sizeof text, "%.2f (", median(each));
    std::string out = text;
    for (size_t i = 0; i < each.size(); ++i) {
      std::snprintf(text, sizeof text, i ? " %.2f" : "%.2f", each[i]);
      out += text;
    }
    return out + ")";
  };
  const bool vtk = vtkShaded.front() > 0;
  const std::string simd = simdTarget();
  std::printf("%-9s %4dpx  as shipped (step %.2g, %s, %s boundaries%s): ours %6.1f ms (%5.1f Ms/s; %s, per-sample "
              "loop %6.1f ms: %.2fx)",
              name.c_str(), o.sizes.front(), shipped.render.step, shipped.render.shading ? "shaded" : "unshaded",
              shipped.render.boundary == RenderSettings::Boundary::Exact ? "exact" : "voxel",
              shipped.groups.empty() && shipped.hidden.empty() ? "" : ", groups/hidden", median(oursShipped),
              median(rateShipped) / 1e6, simd.c_str(), median(loopShipped), median(loopShipped) / median(oursShipped));
  if (vtk) std::printf(", VTK shaded %6.1f ms, VTK ÷ ours %s", median(vtkShaded), ratios(vtkShaded, oursShipped).c_str());
  std::printf("\n%-9s %4dpx  favourable (step 1, unshaded, voxel, all shown):          ours %6.1f ms (%5.1f Ms/s; %s, "
              "per-sample loop %6.1f ms: %.2fx)",
              "", o.sizes.front(), median(oursFavourable), median(rateFavourable) / 1e6, simd.c_str(),
              median(loopFavourable), median(loopFavourable) / median(oursFavourable));
  if (vtk)
    std::printf(", VTK unshaded %6.1f ms, VTK ÷ ours %s", median(vtkUnshaded),
                ratios(vtkUnshaded, oursFavourable).c_str());
  std::printf("  (medians of %d interleaved rounds of %d passes)\n", o.runs, kPassesARound);
  std::fflush(stdout);
}

// RMSE of the sRGB-encoded, clamped images (what a viewer shows), and PSNR in dB.
std::pair<double, double> imageError(const Image& a, const Image& b) {
  double sum = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    const double d = linearToSrgb(std::clamp(a.rgb[i], 0.0f, 1.0f)) - linearToSrgb(std::clamp(b.rgb[i], 0.0f, 1.0f));
    sum += d * d;
  }
  const double rmse = std::sqrt(sum / double(a.rgb.size()));
  return {rmse, rmse > 0 ? 20 * std::log10(1 / rmse) : INFINITY};
}

// One way of rendering in the accuracy table: its boundary rule and classification, and the
// (time, PSNR) of each step and pass count it was measured at.
struct Method {
  RenderSettings::Boundary rule;
  RenderSettings::Classification classification;
  std::vector<std::array<double, 2>> points;  // ms, dB

  std::string name() const {
    return std::string(classification == RenderSettings::Classification::Point ? "point" : "pre-integrated") +
           (rule == RenderSettings::Boundary::Exact ? ", exact" : ", voxel");
  }
  // The best PSNR reached by each time: the points that beat every faster one, by time.
  std::vector<std::array<double, 2>> front() const {
    std::vector<std::array<double, 2>> sorted = points, out;
    std::sort(sorted.begin(), sorted.end());
    for (const auto& p : sorted)
      if (out.empty() || p[1] > out.back()[1]) out.push_back(p);
    return out;
  }
  // The least time at which the front reaches `psnr` dB (infinite if it does not).
  double timeTo(double psnr) const {
    for (const auto& p : front())
      if (p[1] >= psnr) return p[0];
    return INFINITY;
  }
};

// Steps x passes x boundary rules x classifications against one reference (point samples, exact
// boundaries, step 1/16), as a table, and as a plot of each way's best PSNR against the time its
// passes took.
void accuracyTable(const Options& o, const std::string& name) {
  Scene scene = loadScene(o.scenes + "/" + name + ".json", {o.data});
  scene.render.width = scene.render.height = o.accuracySize;
  scene.render.boundary = RenderSettings::Boundary::Exact;
  const SceneData data = prepareScene(scene);
  Scene reference = scene;
  reference.render.step = 1.0 / 16;
  reference.render.classification = RenderSettings::Classification::Point;
  Renderer r(data.volume, data.segmentation, reference);  // with what both rules need
  auto start = Clock::now();
  for (int p = 0; p < o.referencePasses; ++p) r.renderPass();
  const Image truth = r.image();
  std::printf("\n%s %dx%d, reference: point samples, exact boundaries, step 1/16, %d passes (%.0f s)\n", name.c_str(),
              o.accuracySize, o.accuracySize, o.referencePasses, since(start));
  std::printf("classification  rule   step  passes   time (ms)    RMSE     PSNR (dB)\n");
  const std::string plotPath = o.plot.empty() ? name + "_speed_accuracy.png" : o.plot;
  const std::string tablePath = plotPath + ".csv", frontPath = plotPath + ".front.csv";
  std::ofstream table(tablePath);
  table << "classification,rule,step,passes,time_ms,psnr_db\n";
  std::vector<Method> methods;
  for (auto classification : {RenderSettings::Classification::Point, RenderSettings::Classification::Preintegrated})
    for (auto rule : {RenderSettings::Boundary::Voxel, RenderSettings::Boundary::Exact}) {
      Method m{rule, classification, {}};
      const char* ruleName = rule == RenderSettings::Boundary::Exact ? "exact" : "voxel";
      const char* kind = classification == RenderSettings::Classification::Point ? "point" : "preintegrated";
      for (double step : {4.0, 2.0, 1.0, 0.5, 0.25}) {
        Scene s = scene;
        s.render.step = step;
        s.render.boundary = rule;
        s.render.classification = classification;
        r.setScene(s);
        double seconds = 0;
        int done = 0;
        for (int passes : {1, 4, 16, 64}) {
          for (; done < passes; ++done) seconds += r.renderPass().seconds;
          const auto [rmse, psnr] = imageError(r.image(), truth);
          std::printf("%-14s  %-5s  %4.2f  %6d  %10.1f  %9.5f  %8.2f\n", kind, ruleName, step, passes, 1e3 * seconds,
                      rmse, psnr);
          table << kind << "," << ruleName << "," << step << "," << passes << "," << 1e3 * seconds << "," << psnr
                << "\n";
          m.points.push_back({1e3 * seconds, psnr});
        }
      }
      methods.push_back(std::move(m));
    }
  table.close();
  // At equal PSNR: the least time each way needs to reach it.
  std::printf("time to reach a PSNR (ms; the least over steps and passes):\n%-24s", "");
  const std::vector<double> levels{35, 40, 45, 50, 55};
  for (double level : levels) std::printf("  %5.0f dB", level);
  std::printf("\n");
  for (const Method& m : methods) {
    std::printf("%-24s", m.name().c_str());
    for (double level : levels) std::printf("  %8.1f", m.timeTo(level));
    std::printf("\n");
  }
  std::ofstream front(frontPath);
  front << "series,dashed,time_ms,psnr_db\n";
  for (const Method& m : methods)
    for (const auto& p : m.front())
      front << m.name() << "," << (m.rule == RenderSettings::Boundary::Voxel) << "," << p[0] << "," << p[1] << "\n";
  front.close();
  if (!table || !front) throw std::runtime_error("the plot's tables were not written: " + tablePath);
  const std::string title = name + " " + std::to_string(o.accuracySize) + "x" + std::to_string(o.accuracySize) +
                            ": best PSNR by time; reference step 1/16, " + std::to_string(o.referencePasses) + " passes";
  drawPlot(o.self, frontPath, plotPath, title, "time of the passes (ms, 2 threads)", "PSNR (dB)");
  std::printf("plot: %s (table: %s)\n", plotPath.c_str(), tablePath.c_str());
}

// Exact against voxel boundaries on one bundled scene, at its own size and step.
void boundaryTable(const Options& o, const std::string& name) {
  Scene scene = loadScene(o.scenes + "/" + name + ".json", {o.data});
  const SceneData data = prepareScene(scene);
  Scene voxel = scene, exact = scene;
  voxel.render.boundary = RenderSettings::Boundary::Voxel;
  exact.render.boundary = RenderSettings::Boundary::Exact;
  Renderer r(data.volume, data.segmentation, exact);  // with what both rules need
  std::vector<double> voxelMs, exactMs;
  int64_t voxelSamples = 0, exactSamples = 0;  // a pass's, inside shown segments
  for (int i = 0; i < o.runs; ++i) {  // interleaved: both see the same noise
    r.setScene(voxel);
    const PassStats v = r.renderPass();
    voxelMs.push_back(1e3 * v.seconds), voxelSamples = v.samples;
    r.setScene(exact);
    const PassStats e = r.renderPass();
    exactMs.push_back(1e3 * e.seconds), exactSamples = e.samples;
  }
  Scene reference = exact;
  reference.render.step = 1.0 / 16;
  r.setScene(reference);
  const auto start = Clock::now();
  for (int p = 0; p < o.referencePasses; ++p) r.renderPass();
  const Image truth = r.image();
  const double referenceSeconds = since(start);
  auto error = [&](const Scene& s) {
    r.setScene(s);
    for (int p = 0; p < 16; ++p) r.renderPass();
    return imageError(r.image(), truth);
  };
  const auto [voxelRmse, voxelPsnr] = error(voxel);
  const auto [exactRmse, exactPsnr] = error(exact);
  std::printf(
      "%-8s %dx%d step %.2f: pass voxel %.1f ms, exact %.1f ms (%.2fx, medians of %d; samples %.2f M, %.2f M); "
      "against exact at step 1/16 (%d passes, %.0f s), 16 passes: voxel RMSE %.5f (%.2f dB), exact RMSE %.5f "
      "(%.2f dB)\n",
      name.c_str(), scene.render.width, scene.render.height, scene.render.step, median(voxelMs), median(exactMs),
      median(exactMs) / median(voxelMs), o.runs, double(voxelSamples) / 1e6, double(exactSamples) / 1e6,
      o.referencePasses, referenceSeconds, voxelRmse, voxelPsnr, exactRmse, exactPsnr);
}

std::vector<int> parseSizes(const std::string& text) {
  std::vector<int> sizes;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) sizes.push_back(std::stoi(item));
  return sizes;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  o.self = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--data")
      o.data = value();
    else if (a == "--scenes")
      o.scenes = value();
    else if (a == "--runs")
      o.runs = std::stoi(value());
    else if (a == "--sizes")
      o.sizes = parseSizes(value());
    else if (a == "--only")
      o.only = value();
    else if (a == "--vtk")
      o.vtkScript = value();
    else if (a == "--accuracy")
      o.accuracy = true;
    else if (a == "--accuracy-size")
      o.accuracySize = std::stoi(value());
    else if (a == "--reference-passes")
      o.referencePasses = std::stoi(value());
    else if (a == "--plot")
      o.plot = value();
    else if (a == "--boundaries")
      o.boundaries = true;
    else if (a == "--shipped")
      o.shipped = true;
    else if (a == "--simd")
      o.simd = value();
    else {
      std::fprintf(stderr, "unknown option %s (see the comment at the top of render_bench.cpp)\n", a.c_str());
      return 2;
    }
  }
  try {
    setSimdTarget(o.simd);
    if (o.shipped) {
      for (const char* name : {"tooth", "bonsai", "aneurism"})
        if (o.only.empty() || o.only == name) shippedTable(o, name);
      return 0;
    }
    if (o.boundaries) {
      for (const char* name : {"nucleon", "tooth"})
        if (o.only.empty() || o.only == name) boundaryTable(o, name);
      return 0;
    }
    if (o.accuracy) {
      accuracyTable(o, o.only.empty() ? "tooth" : o.only);
      return 0;
    }
    for (const char* name : {"tooth", "bonsai", "aneurism"})
      if (o.only.empty() || o.only == name) speedTable(o, name);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render_bench: %s\n", e.what());
    return 1;
  }
}
