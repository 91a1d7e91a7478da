// The cache of large blocks behind LargeVector: freed blocks stay resident for the next array until
// trimmed to a few of each size or released, as resident memory (VmRSS) shows.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "topology/base/large_vector.h"

using namespace topovol;

namespace {

double residentMiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

}  // namespace

TEST_CASE("freed large blocks stay cached until trimmed to a few of a size or released", "[base]") {
#if defined(__SANITIZE_ADDRESS__)
  WARN("AddressSanitizer holds freed memory in its quarantine: resident memory tells nothing here");
  return;
#endif
  releaseCachedBlocks();
  const double before = residentMiB();
  constexpr size_t kBlock = size_t(64) << 20;
  {
    std::vector<LargeVector<uint8_t>> arrays;
    for (int i = 0; i < 4; ++i) arrays.emplace_back(kBlock, uint8_t(1));  // resident: written
  }
  CHECK(residentMiB() - before > 4 * 64 - 16);  // freed, but kept
  trimCachedBlocks(1);
  const double trimmed = residentMiB() - before;
  CHECK(trimmed > 64 - 16);
  CHECK(trimmed < 64 + 16);
  LargeVector<uint8_t> again(kBlock);  // the kept block, already resident
  CHECK(again.size() == kBlock);
  releaseCachedBlocks();
  CHECK(residentMiB() - before < 64 + 16);
}
