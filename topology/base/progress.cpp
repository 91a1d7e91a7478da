// Progress reporting and cancellation.
#include "topology/base/progress.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

namespace topovol {

namespace {
std::atomic<int> interruptedBy{0};
static_assert(std::atomic<int>::is_always_lock_free, "interrupt() must be async-signal-safe");

int64_t nowNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

void interrupt(int signal) noexcept { interruptedBy.store(signal, std::memory_order_relaxed); }

int interruptSignal() noexcept { return interruptedBy.load(std::memory_order_relaxed); }

void Progress::begin(std::string name, int64_t total, std::string unit) {
  check();
  std::function<void(const std::string&)> listener;
  {
    std::lock_guard lock(mutex_);
    listener = stageListener_;
  }
  if (listener) listener(name);
  std::lock_guard lock(mutex_);
  stage_ = std::move(name);
  unit_ = std::move(unit);
  began_ = nowNanoseconds();
  done_.store(0, std::memory_order_relaxed);
  total_.store(total, std::memory_order_relaxed);
}

void Progress::pause() {
  std::function<void()> listener;
  {
    std::lock_guard lock(mutex_);
    stage_.clear();
    listener = pauseListener_;
  }
  if (listener) listener();
}

void Progress::setPauseListener(std::function<void()> listener) {
  std::lock_guard lock(mutex_);
  pauseListener_ = std::move(listener);
}

void Progress::setStageListener(std::function<void(const std::string&)> listener) {
  std::lock_guard lock(mutex_);
  stageListener_ = std::move(listener);
}

void Progress::advance(int64_t units) {
  done_.fetch_add(units, std::memory_order_relaxed);
  check();
}

void Progress::check() const {
  if (cancelled_.load(std::memory_order_relaxed) || interruptSignal() != 0) throw Cancelled();
}

Progress::Snapshot Progress::snapshot() const {
  std::lock_guard lock(mutex_);
  return {stage_, unit_, done_.load(std::memory_order_relaxed), total_.load(std::memory_order_relaxed),
          1e-9 * double(nowNanoseconds() - began_)};
}

std::string progressText(const Progress::Snapshot& s) {
  char text[256];
  int n = std::snprintf(text, sizeof text, "%s", s.stage.c_str());
  auto append = [&](auto... args) {
    if (n >= 0 && n < int(sizeof text)) n += std::snprintf(text + n, sizeof text - size_t(n), args...);
  };
  if (s.total > 0) {
    const double fraction = std::clamp(double(s.done) / double(s.total), 0.0, 1.0);
    if (s.unit.empty())
      append("  %3.0f %%", 100 * fraction);
    else
      append("  %lld/%lld %s", static_cast<long long>(std::min(s.done, s.total)), static_cast<long long>(s.total),
             s.unit.c_str());
    append("  %.1f s", s.seconds);
    const double left = fraction > 0.02 ? s.seconds * (1 - fraction) / fraction : 0;
    if (s.seconds > 1 && left >= 1) append(", about %.0f s left", left);
  } else {
    append("  %.1f s", s.seconds);
  }
  return text;
}

Progress& noProgress() {
  static Progress progress;
  return progress;
}

}  // namespace topovol
