// One computation on a thread of its own, polled by the UI thread (which never waits for it).
#pragma once

#include <chrono>
#include <future>
#include <optional>
#include <utility>

namespace topovol {

template <class T> class BackgroundJob {
 public:
  template <class F> void start(F&& work) {
    started_ = std::chrono::steady_clock::now();
    future_ = std::async(std::launch::async, std::forward<F>(work));
  }
  bool running() const { return future_.valid(); }
  // The result once the work is done (rethrowing what it threw), else nothing.
  std::optional<T> take() {
    if (!running() || future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return std::nullopt;
    return future_.get();
  }
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count(); }

 private:
  std::future<T> future_;
  std::chrono::steady_clock::time_point started_;
};

}  // namespace topovol
