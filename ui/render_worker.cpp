// The render thread: takes scenes, renders passes, hands out the latest image.
#include "ui/render_worker.h"


#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <tbb/task_scheduler_observer.h>

namespace topovol {

namespace {

// The render threads yield to the UI thread and to the software OpenGL that shows the image: on a
// 2-core machine they would otherwise take their time slices, and every frame of the window (and
// the first image after a change) would wait. Linux gives each thread its own nice value; raising
// it needs no privilege. The README's `topovol view` section gives the measurements behind the value.
void yieldToForeground() {
  constexpr int kNice = 10;
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kNice);
}

class BackgroundWorkers : public tbb::task_scheduler_observer {
 public:
  BackgroundWorkers() { observe(true); }
  ~BackgroundWorkers() override { observe(false); }
  void on_scheduler_entry(bool isWorker) override {
    if (isWorker) yieldToForeground();
  }
};

RendererOptions everything() {
  RendererOptions o;
  o.allSegments = true;
  o.gradients = true;
  o.previewFactor = 8;  // while the view moves, the first image counts more than its detail
  return o;
}

}  // namespace

RenderWorker::RenderWorker(const Volume& volume, std::shared_ptr<const Segmentation> segmentation, const Scene& scene,
                           std::function<void()> published)
    : volume_(volume),
      published_(std::move(published)),
      pendingSegmentation_(std::move(segmentation)),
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

uint64_t RenderWorker::update(const Scene& scene) { return hand(nullptr, scene); }

uint64_t RenderWorker::rebuild(std::shared_ptr<const Segmentation> segmentation, const Scene& scene) {
  return hand(std::move(segmentation), scene);
}

// The segmentation and the scene go to the render thread together, under one lock: taken apart, a
// thread finishing a pass between the two took a segmentation without a scene (seen under load).
uint64_t RenderWorker::hand(std::shared_ptr<const Segmentation> segmentation, const Scene& scene) {
  uint64_t number;
  {
    std::lock_guard lock(mutex_);
    if (segmentation) pendingSegmentation_ = std::move(segmentation);
    pending_ = scene;
    number = ++pendingNumber_;
    cancel_ = true;
  }
  wake_.notify_all();
  return number;
}

std::shared_ptr<const Frame> RenderWorker::latest(uint64_t version) const {
  std::lock_guard lock(mutex_);
  if (!frame_ || frame_->version <= version) return nullptr;
  return frame_;
}

RenderWorker::Pick RenderWorker::pick(double px, double py, const Segmentation* segmentation) const {
  std::shared_lock lock(rendererMutex_);
  if (!renderer_ || builtFor_ != segmentation) return {};
  return {true, renderer_->pick(px, py)};
}

std::optional<Progress::Snapshot> RenderWorker::building() const {
  if (!building_) return std::nullopt;
  return buildProgress_.snapshot();
}

void RenderWorker::loop() {
  yieldToForeground();
  // TBB's threads, while this worker runs (a static observer would outlive TBB's teardown at exit,
  // leaking its registration).
  BackgroundWorkers workers;
  while (true) {
    std::optional<Scene> scene;
    std::shared_ptr<const Segmentation> segmentation;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || pending_ || (renderer_ && renderer_->passes() < targetPasses_); });
      if (stop_) return;
      scene.swap(pending_);
      if (scene) renderingNumber_ = pendingNumber_;
      cancel_ = false;
      segmentation.swap(pendingSegmentation_);
    }
    auto next = std::make_shared<Frame>();
    try {
      const bool newSegmentation = segmentation != nullptr;
      if (newSegmentation) segmentation_ = std::move(segmentation);
      // A new segmentation, or a scene the renderer was not built for (exact boundaries asked of
      // one built for voxel ones): build it again.
      if (newSegmentation || (scene && !renderer_->canApply(*scene))) {
        building_ = true;
        RendererOptions options = everything();
        options.progress = &buildProgress_;
        auto built = std::make_unique<Renderer>(volume_, *segmentation_, *scene, options);
        std::unique_lock swap(rendererMutex_);
        renderer_ = std::move(built);
        builtFor_ = segmentation_.get();
        building_ = false;
      }
      if (scene) {  // a change: apply it, and show a preview at once
        {
          std::unique_lock apply(rendererMutex_);
          renderer_->setScene(*scene);
        }
        targetPasses_ = scene->render.passes;
        const PassStats s = renderer_->renderPreview();
        next->image = renderer_->preview();  // small: the screen's texture stretches it
        next->msPerPass = 1e3 * s.seconds;
      } else {
        const PassStats s = renderer_->renderPass(&cancel_);
        if (s.cancelled) continue;  // a newer view is waiting
        next->image = renderer_->image();
        next->passes = renderer_->passes();
        next->msPerPass = 1e3 * s.seconds;
      }
      error_.clear();
    } catch (const std::exception& e) {  // a scene the renderer refuses: say so, keep the last image
      building_ = false;
      error_ = e.what();
      targetPasses_ = 0;
      if (frame_) *next = *frame_;  // the last image, with the message
      next->error = error_;
    }
    if (next->srgb.empty()) next->srgb = toSrgb8(next->image);
    {
      std::lock_guard lock(mutex_);
      next->version = (frame_ ? frame_->version : 0) + 1;
      next->scene = renderingNumber_;
      next->error = error_;
      frame_ = std::move(next);
    }
    if (published_) published_();
  }
}

}  // namespace topovol
