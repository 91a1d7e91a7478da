// The terminal progress line.
#include "src/status_line.h"

#include <chrono>
#include <cstdio>

#include <unistd.h>

namespace topovol {

StatusLine::StatusLine(std::string command, Progress& progress, bool quiet)
    : command_(std::move(command)), progress_(progress) {
  if (quiet || !::isatty(STDERR_FILENO)) return;
  progress_.setPauseListener([this] {
    std::lock_guard lock(mutex_);
    clear();
  });
  thread_ = std::thread([this] { run(); });
}

StatusLine::~StatusLine() {
  if (!thread_.joinable()) return;
  progress_.setPauseListener({});
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void StatusLine::clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

void StatusLine::run() {
  std::unique_lock lock(mutex_);
  // The first line after a moment: quick commands print none.
  while (!wake_.wait_for(lock, std::chrono::milliseconds(drawn_ ? 200 : 300), [this] { return stop_; })) {
    const Progress::Snapshot s = progress_.snapshot();
    if (s.stage.empty()) continue;
    std::fprintf(stderr, "\r%s: %s\033[K", command_.c_str(), progressText(s).c_str());
    std::fflush(stderr);
    drawn_ = true;
  }
  clear();
}

}  // namespace topovol
