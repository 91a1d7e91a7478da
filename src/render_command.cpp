// topovol render: a scene to an image, through the same Renderer the window uses.
#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>

#include "render/output/output.h"
#include "render/renderer.h"
#include "render/scene/scene.h"
#include "src/commands.h"
#include "topology/base/base.h"

namespace topovol {

namespace {

void applyOverrides(const RenderOptions& o, Scene& scene) {
  if (o.passes) scene.render.passes = *o.passes;
  if (o.width) scene.render.width = *o.width;
  if (o.height) scene.render.height = *o.height;
  if (o.step) scene.render.step = *o.step, scene.render.stepFromSpacing = false;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double mebibytes(int64_t bytes) { return double(bytes) / (1 << 20); }

}  // namespace

int runRender(const RenderOptions& o, Progress& progress) {
  checkImagePath(o.output);
  Scene scene = loadSceneOrVolume(o.scenePath, dataSearchPath(o.dataDir), o.volumeFile);
  checkOutputsApart({o.output}, {o.scenePath, scene.volume.path, scene.render.path.skyMap});
  applyOverrides(o, scene);
  const auto start = std::chrono::steady_clock::now();
  const SceneData data = prepareScene(scene, progress, Resegment::No);
  completeScene(scene, data);
  const double topologySeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  progress.begin("building the segment grids and bricks");
  Renderer renderer(data.volume, data.segmentation, scene);
  const RenderMemory m = renderer.memory();
  progress.pause();
  std::cout << "scene     " << o.scenePath << ": " << data.segmentation.segments.size() << " segments, "
            << scene.hidden.size() << " hidden, topology " << std::fixed << std::setprecision(2) << topologySeconds
            << " s\n";
  std::cout << "memory    segment grids " << mebibytes(m.grids) << " MiB (" << m.activeVoxels << " active voxels, "
            << m.gridLeaves << " leaves), bricks " << mebibytes(m.bricks) << " MiB (" << m.brickCount << ")\n";

  const PassStats preview = renderer.renderPreview();
  progress.begin("rendering", scene.render.passes, "passes");
  std::vector<double> passSeconds;
  int64_t samples = 0, leaves = 0, capped = 0;
  for (int p = 0; p < scene.render.passes; ++p) {
    const PassStats s = renderer.renderPass();
    passSeconds.push_back(s.seconds);
    samples += s.samples;
    leaves += s.leaves;
    capped += s.capped;
    progress.advance(1);
  }
  progress.begin("writing the image");
  writeImage(renderer.image(), o.output);
  progress.pause();
  const double perPass = median(passSeconds);
  const double rate = double(samples) / scene.render.passes / std::max(perPass, 1e-9) / 1e6;
  std::cout << "render    " << scene.render.width << "x" << scene.render.height << ", preview " << std::setprecision(1)
            << 1e3 * preview.seconds << " ms, " << scene.render.passes << " passes, median " << 1e3 * perPass
            << " ms/pass, ";
  if (scene.render.mode == RenderSettings::Mode::Path) {
    std::cout << "paths, " << rate << " M collisions/s";
    if (capped > 0) std::cout << ", " << capped << " path(s) stopped at the collision cap";
    std::cout << "\n";
  } else {
    std::cout << "step " << scene.render.step << ", " << rate << " M samples/s, "
              << double(leaves) / scene.render.passes / (double(scene.render.width) * scene.render.height)
              << " leaves/ray\n";
  }
  std::cout << "wrote     " << o.output << "\n";
  return kExitOk;
}

}  // namespace topovol
