// The memory available to work, from /proc/meminfo and $TOPOVOL_MEMORY_LIMIT.
#include "topology/base/memory.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>

#include "topology/base/error.h"

namespace topovol {

namespace {

std::string amount(double bytes) {
  char text[32];
  if (bytes >= double(int64_t{1} << 30))
    std::snprintf(text, sizeof text, "%.1f GiB", bytes / double(int64_t{1} << 30));
  else
    std::snprintf(text, sizeof text, "%.0f MiB", bytes / double(1 << 20));
  return text;
}

}  // namespace

int64_t memoryAvailable() {
  int64_t available = std::numeric_limits<int64_t>::max();
  std::ifstream info("/proc/meminfo");
  std::string key;
  int64_t kib = 0;
  while (info >> key >> kib) {
    if (key == "MemAvailable:") available = kib * 1024;
    info.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
  }
  if (const char* limit = std::getenv("TOPOVOL_MEMORY_LIMIT")) {
    char* end = nullptr;
    const long long bytes = std::strtoll(limit, &end, 10);
    if (end != limit && *end == '\0' && bytes > 0 && bytes < available) available = bytes;
  }
  return available;
}

void checkMemory(double bytes, const std::string& what, const std::string& how) {
  const int64_t available = memoryAvailable();
  if (bytes > double(available))
    throw InputError(what + ": needs about " + amount(bytes) + " for " + how + ", and " + amount(double(available)) +
                     " are available");
}

}  // namespace topovol
