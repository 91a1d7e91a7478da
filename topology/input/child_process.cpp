// Fork, a pipe of records, and the child's end.
#include "topology/input/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace topovol {

void RecordPipe::write(const void* data, std::size_t n) const {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t done = ::write(fd, p, n);
    if (done < 0 && errno == EINTR) continue;
    if (done <= 0) _exit(3);  // only the child writes: the parent is gone
    p += done, n -= std::size_t(done);
  }
}

bool RecordPipe::read(void* data, std::size_t n) const {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t done = ::read(fd, p, n);
    if (done < 0 && errno == EINTR) continue;
    if (done < 0) throw std::runtime_error(std::string("reading from the reader process: ") + std::strerror(errno));
    if (done == 0) return false;
    p += done, n -= std::size_t(done);
  }
  return true;
}

void RecordPipe::writeText(const std::string& text) const {
  const uint64_t n = text.size();
  write(&n, sizeof n);
  write(text.data(), text.size());
}

bool RecordPipe::readText(std::string& text, std::size_t most) const {
  uint64_t n = 0;
  if (!read(&n, sizeof n) || n > most) return false;
  text.resize(n);
  return read(text.data(), n);
}

void limitChildMemory(std::size_t extraBytes) {
  std::size_t pages = 0;
  std::ifstream("/proc/self/statm") >> pages;  // the address space's size, in pages
  const rlim_t cap = rlim_t(pages) * rlim_t(sysconf(_SC_PAGESIZE)) + rlim_t(extraBytes);
  rlimit limit{};
  getrlimit(RLIMIT_AS, &limit);
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= cap) return;  // only ever lowered
  limit.rlim_cur = cap;
  setrlimit(RLIMIT_AS, &limit);
}

void restartChildTimer(unsigned seconds) { alarm(seconds); }

int runInChild(const std::function<void(const RecordPipe&)>& child,
               const std::function<void(const RecordPipe&)>& parent) {
  int ends[2];
  if (pipe(ends) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) {
    close(ends[0]), close(ends[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    // The faults the child exists to contain end it, as the parent expects: not the handlers an
    // instrumented build installs (libFuzzer's would write each as its own crash).
    for (const int fault : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGALRM}) signal(fault, SIG_DFL);
    close(ends[0]);
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) dup2(null, STDERR_FILENO);
    try {
      child(RecordPipe{ends[1]});
    } catch (...) {
      _exit(4);
    }
    _exit(0);
  }
  close(ends[1]);
  auto reap = [&] {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  };
  try {
    parent(RecordPipe{ends[0]});
  } catch (...) {
    close(ends[0]);
    kill(pid, SIGKILL);
    reap();
    throw;
  }
  close(ends[0]);
  return reap();
}

}  // namespace topovol
