// The renderer a command or a window drives: built once from a volume, its segmentation and a
// scene, then asked for passes. A pass is one jittered sample per pixel added to a running mean;
// after k passes the image depends on the scene and k alone, never on threads or tile order.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "render/image.h"
#include "topology/base/base.h"
#include "render/scene/scene.h"
#include "topology/input/input.h"
#include "topology/topology.h"

namespace topovol {

struct RendererOptions {
  bool allSegments = false;  // grids for hidden segments too, so that showing one needs no rebuild
  bool gradients = false;    // keep what shading needs even when the scene does not shade
  int previewFactor = 4;     // the preview casts one ray per previewFactor^2 pixels
  Progress* progress = nullptr;  // told each of the build's kBuildStages stages as it starts
};

// The renderer's build: segment grids, bricks, corner labels (exact boundaries), Embree scene.
constexpr int kBuildStages = 4;

struct PassStats {
  double seconds = 0;
  int64_t rays = 0;
  int64_t samples = 0;  // taken inside shown segments (paths: tentative collisions)
  int64_t leaves = 0;   // leaves with visible bricks the rays crossed
  int64_t capped = 0;   // paths stopped at their collision cap (kMostCollisions)
  bool cancelled = false;
};

struct RenderMemory {
  int64_t grids = 0, gridLeaves = 0, activeVoxels = 0;  // the OpenVDB segment grids
  int64_t bricks = 0, brickCount = 0;                   // the marcher's bricks and value blocks
  int64_t frame = 0;                                    // accumulation buffers
};

// The instruction sets the marcher's SIMD sample batches can use on this machine, best first
// (Highway's names: "AVX3", "AVX2", "SSE4", "SCALAR", ...). By default passes use the best if it
// holds eight lanes of doubles (AVX-512), else the per-sample loop alone; setSimdTarget names a
// target to use, "none" for the per-sample loop, "" for the default. The image is the same bits
// under each (tested). For tests and benchmarks; not while a pass runs. Throws
// std::invalid_argument for a name not listed.
std::vector<std::string> simdTargets();
void setSimdTarget(const std::string& name);
std::string simdTarget();  // the one passes use now, or "none"

// Reads the scene's sky map (render.path.sky.map) in path mode, as the Renderer will, so that a
// command refuses a bad one before its other work (the export, whose Blender script lights by it).
// Throws InputError naming the scene, the key and the map.
void checkSkyMap(const Scene& scene);

class Renderer {
 public:
  // Builds the grids, bricks and Embree scene for the segments the scene shows (see
  // RendererOptions). Throws InputError naming the scene file if a group or `hidden` names a
  // segment that does not exist at the scene's threshold.
  Renderer(const Volume& volume, const Segmentation& segmentation, const Scene& scene, RendererOptions options = {});
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  ~Renderer();

  // Whether setScene(scene) can apply `scene` without a rebuild: it shows no segment without a
  // grid and shades only if gradients were kept.
  bool canApply(const Scene& scene) const;
  // Takes the camera, transfer functions, hidden segments, image size and render settings of
  // `scene` (same volume and threshold) and restarts the passes. Hiding or showing a segment only
  // switches its Embree geometry. Requires canApply(scene).
  void setScene(const Scene& scene);

  // A cheap preview: one ray per previewFactor^2 pixels, a step of at least one voxel and the
  // nearest-voxel boundary rule, shown until the first full pass is done.
  PassStats renderPreview();
  // One more full pass. If *cancel turns true meanwhile, the pass stops early and counts for
  // nothing (the image stays as it was): a window cancels it when the view changes.
  PassStats renderPass(const std::atomic<bool>* cancel = nullptr);

  // The segment under image position (px, py) (pixels from the top-left corner of the scene's
  // image): the first to add opacity along the ray through it (firstVisibleSegment), or nothing.
  // It only reads, so it may run while another thread renders a pass, but not during setScene.
  std::optional<uint32_t> pick(double px, double py) const;

  int passes() const;
  Image image() const;           // the mean of the passes so far (black before the first)
  const Image& preview() const;  // the preview at its own size (1 / previewFactor)
  const Camera& camera() const;
  RenderMemory memory() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace topovol
