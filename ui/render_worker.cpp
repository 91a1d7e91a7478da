#include "ui/render_worker.h"

namespace topovol {

namespace {

RendererOptions everything() {
  RendererOptions o;
  o.allSegments = true;
  o.gradients = true;
  o.previewFactor = 8;  // while the view moves, the first image counts more than its detail
  return o;
}

}  // namespace

RenderWorker::RenderWorker(const Volume& volume, const Segmentation& segmentation, const Scene& scene)
    : volume_(volume),
      renderer_(std::make_unique<Renderer>(volume, segmentation, scene, everything())),
      pending_(scene) {
  thread_ = std::thread([this] { loop(); });
}

RenderWorker::~RenderWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

uint64_t RenderWorker::update(const Scene& scene) {
  uint64_t number;
  {
    std::lock_guard lock(mutex_);
    pending_ = scene;
    number = ++pendingNumber_;
    cancel_ = true;
  }
  wake_.notify_all();
  return number;
}

uint64_t RenderWorker::rebuild(std::shared_ptr<const Segmentation> segmentation, const Scene& scene) {
  {
    std::lock_guard lock(mutex_);
    pendingSegmentation_ = std::move(segmentation);
  }
  return update(scene);
}

std::optional<Frame> RenderWorker::latest(uint64_t version) const {
  std::lock_guard lock(mutex_);
  if (frame_.version <= version) return std::nullopt;
  return frame_;
}

void RenderWorker::loop() {
  while (true) {
    std::optional<Scene> scene;
    std::shared_ptr<const Segmentation> segmentation;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_ || renderer_->passes() < targetPasses_; });
      if (stop_) return;
      scene.swap(pending_);
      if (scene) renderingNumber_ = pendingNumber_;
      cancel_ = false;
      segmentation.swap(pendingSegmentation_);
    }
    Frame next;
    try {
      if (segmentation) renderer_ = std::make_unique<Renderer>(volume_, *segmentation, *scene, everything());
      if (scene) {  // a change: apply it, and show a preview at once
        renderer_->setScene(*scene);
        targetPasses_ = scene->render.passes;
        const PassStats s = renderer_->renderPreview();
        next.image = renderer_->previewImage();
        next.msPerPass = 1e3 * s.seconds;
      } else {
        const PassStats s = renderer_->renderPass(&cancel_);
        if (s.cancelled) continue;  // a newer view is waiting
        next.image = renderer_->image();
        next.passes = renderer_->passes();
        next.msPerPass = 1e3 * s.seconds;
      }
      error_.clear();
    } catch (const std::exception& e) {  // a scene the renderer refuses: say so, keep the last image
      error_ = e.what();
      targetPasses_ = 0;
      std::lock_guard lock(mutex_);
      frame_.error = error_;
      frame_.scene = renderingNumber_;
      ++frame_.version;
      continue;
    }
    next.srgb = toSrgb8(next.image);
    std::lock_guard lock(mutex_);
    next.version = frame_.version + 1;
    next.scene = renderingNumber_;
    next.error = error_;
    frame_ = std::move(next);
  }
}

}  // namespace topovol
