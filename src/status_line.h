// The command line's progress report: one line on stderr, redrawn five times a second while the
// work runs ("topovol analyze: join and split sweeps  45 %  12.3 s, about 15 s left"), cleared
// when the work pauses to print (Progress::pause) and when done. Silent when stderr is not a
// terminal or with --quiet.
#pragma once

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "topology/base/base.h"

namespace topovol {

class StatusLine {
 public:
  StatusLine(std::string command, Progress& progress, bool quiet);
  ~StatusLine();
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;

 private:
  void run();
  void clear();  // with mutex_ held
  std::string command_;
  Progress& progress_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, drawn_ = false;
  std::thread thread_;
};

}  // namespace topovol
