// Progress of long work and the way to stop it (after OpenVDB's util/NullInterrupter.h).
// The work calls begin() as each stage starts and advance() as units of it are done; a reporter
// (the command line's status line, the window's bar) reads snapshot() from another thread.
// cancel(), or a signal the process was asked to stop by (see interrupt()), makes the work's next
// begin(), advance() or check() throw Cancelled. Every member is thread-safe.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <string>

namespace topovol {

struct Cancelled : std::exception {
  const char* what() const noexcept override { return "cancelled"; }
};

// Records that the process was asked to stop by `signal` (async-signal-safe): every Progress's
// work stops at its next check, and TemporaryFile::commit refuses to rename.
void interrupt(int signal) noexcept;
// The signal interrupt() recorded, or 0.
int interruptSignal() noexcept;

class Progress {
 public:
  // Stage `name` starts, with `total` units of work (0: unknown), shown as a percentage, or as
  // "done/total unit" when `unit` is given (render passes).
  void begin(std::string name, int64_t total = 0, std::string unit = {});
  // `units` more units of the current stage are done.
  void advance(int64_t units);
  // No stage runs: the work is about to print. Calls the pause listener (a reporter clears its
  // line) before returning.
  void pause();
  void setPauseListener(std::function<void()> listener);
  // Calls listener(name) as each stage begins, before it starts (a benchmark notes the memory
  // the stage before it reached).
  void setStageListener(std::function<void(const std::string&)> listener);
  // Throws Cancelled when cancel() or interrupt() was called.
  void check() const;
  void cancel() noexcept { cancelled_.store(true, std::memory_order_relaxed); }

  struct Snapshot {
    std::string stage, unit;
    int64_t done = 0, total = 0;
    double seconds = 0;  // since the stage began
  };
  Snapshot snapshot() const;

 private:
  mutable std::mutex mutex_;  // guards stage_, unit_, began_ and the listeners
  std::string stage_, unit_;
  std::function<void()> pauseListener_;
  std::function<void(const std::string&)> stageListener_;
  int64_t began_ = 0;  // steady-clock nanoseconds
  std::atomic<int64_t> done_{0}, total_{0};
  std::atomic<bool> cancelled_{false};
};

// One line for a snapshot: "join and split sweeps  45 %  12.3 s, about 15 s left".
std::string progressText(const Progress::Snapshot& s);

// A Progress nobody reads, for callers that want no report; it still stops on interrupt().
Progress& noProgress();

}  // namespace topovol
