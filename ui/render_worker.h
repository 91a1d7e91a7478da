// The window's renderer on a thread of its own: the UI hands it scenes and takes the latest
// finished image, and never waits for a pass.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <shared_mutex>
#include <string>
#include <thread>

#include "render/renderer.h"

namespace topovol {

struct Frame {
  Image image;                // linear RGB; the preview at its own (reduced) size
  std::vector<uint8_t> srgb;  // the same as 8-bit sRGB, for the screen (made on the render thread)
  int passes = 0;             // 0: the preview
  double msPerPass = 0;       // of the last pass
  uint64_t version = 0;       // increases with every published frame
  uint64_t scene = 0;         // which update() it shows (0: the scene given at construction)
  std::string error;          // why the last rebuild failed (the previous segmentation stays shown)
};

class RenderWorker {
 public:
  // Builds, on its thread, a renderer that can show every segment and shade (so no scene change
  // needs a rebuild) and starts rendering `scene`. `published` (if set) is called on the render
  // thread after each new frame, e.g. to wake the UI's event loop.
  RenderWorker(const Volume& volume, std::shared_ptr<const Segmentation> segmentation, const Scene& scene,
               std::function<void()> published = {});
  ~RenderWorker();  // stops after the pass in progress

  // Restarts the refinement with `scene` (camera, transfer functions, hidden segments, settings);
  // returns its number, which the frames rendered from it carry.
  uint64_t update(const Scene& scene);
  // Like update(), with a new segmentation of the same volume (a new threshold): the segment
  // volume, bricks and Embree scene are rebuilt on the render thread.
  uint64_t rebuild(std::shared_ptr<const Segmentation> segmentation, const Scene& scene);
  // The latest frame if it is newer than `version`, else null.
  std::shared_ptr<const Frame> latest(uint64_t version) const;
  // The segment under image position (px, py) in the scene last applied (Renderer::pick), if the
  // renderer shows `segmentation` (the caller's: during a rebuild it still shows the last one).
  // Runs on the caller's thread, beside the pass in progress.
  struct Pick {
    bool ready = false;  // false: the renderer is not (yet) built for `segmentation`
    std::optional<uint32_t> segment;
  };
  Pick pick(double px, double py, const Segmentation* segmentation) const;
  // While the renderer builds (segment grids, bricks, Embree scene): its stage, the stages done
  // of kBuildStages and the stage's seconds; nothing otherwise.
  std::optional<Progress::Snapshot> building() const;

 private:
  void loop();
  uint64_t hand(std::shared_ptr<const Segmentation> segmentation, const Scene& scene);

  const Volume& volume_;
  const std::function<void()> published_;
  std::unique_ptr<Renderer> renderer_;  // made on the render thread
  // Held by the render thread to replace the renderer or give it a scene, shared by pick().
  mutable std::shared_mutex rendererMutex_;
  const Segmentation* builtFor_ = nullptr;  // the segmentation renderer_ shows (under rendererMutex_)
  std::shared_ptr<const Segmentation> pendingSegmentation_;
  std::shared_ptr<const Segmentation> segmentation_;  // the renderer's (made on the render thread)
  std::string error_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<Scene> pending_;
  uint64_t pendingNumber_ = 0, renderingNumber_ = 0;
  int targetPasses_ = 0;
  bool stop_ = false;
  std::atomic<bool> cancel_{false};         // set by update(): the pass in progress is for an old view
  Progress buildProgress_;
  std::atomic<bool> building_{false};
  std::shared_ptr<const Frame> frame_;      // shared with the UI, never changed once published
  std::thread thread_;
};

}  // namespace topovol
