// Running a library's reader in a child process, so that an abort inside it (Debian's GDCM keeps
// its assertions, and some corrupt files reach them) ends the child, not TopoVol.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

namespace topovol {

// A pipe end the child writes records to and the parent reads them from.
struct RecordPipe {
  int fd = -1;
  // Writes or reads exactly `n` bytes; read returns false at the end of the stream (the child ended).
  void write(const void* data, std::size_t n) const;
  bool read(void* data, std::size_t n) const;
  // A length and that many bytes; readText returns false past the end or for more than `most`.
  void writeText(const std::string& text) const;
  bool readText(std::string& text, std::size_t most) const;
};

// Forks: the child runs `child(pipe)` with its standard error closed (a library's messages are
// not TopoVol's) and the default action for fault signals (an abort ends it), and exits; the parent runs `parent(pipe)` on the records as they come, then
// waits for the child. Returns 0 if the child exited normally, else the signal that ended it. An
// exception from `parent` ends the child and is rethrown.
int runInChild(const std::function<void(const RecordPipe&)>& child,
               const std::function<void(const RecordPipe&)>& parent);

// In the child: caps its address space at what it maps now plus `extraBytes` (an allocation past
// that fails), so that a corrupt length cannot make the library fill the machine's memory.
void limitChildMemory(std::size_t extraBytes);

// In the child: ends it (SIGALRM) unless this is called again within `seconds` (a reader that
// loops on a corrupt file).
void restartChildTimer(unsigned seconds);

}  // namespace topovol
