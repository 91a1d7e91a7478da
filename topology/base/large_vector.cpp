// The cache of large blocks behind LargeVector.
#include "topology/base/large_vector.h"

#include <cstdlib>
#include <map>
#include <mutex>

#include <sys/mman.h>

namespace topovol {

namespace {

std::size_t rounded(std::size_t bytes) { return (bytes + kLargeBlock - 1) / kLargeBlock * kLargeBlock; }

struct BlockCache {
  std::mutex mutex;
  std::multimap<std::size_t, void*> free;  // by rounded size
};

BlockCache& cache() {
  static BlockCache* c = new BlockCache;  // never destroyed: vectors may outlive static destructors
  return *c;
}

}  // namespace

void* allocateLargeBlock(std::size_t bytes) {
  const std::size_t size = rounded(bytes);
  {
    BlockCache& c = cache();
    std::lock_guard lock(c.mutex);
    // Reuse a block of this size, or one at most twice as large.
    auto it = c.free.lower_bound(size);
    if (it != c.free.end() && it->first <= 2 * size) {
      void* block = it->second;
      c.free.erase(it);
      return block;
    }
  }
  void* block = std::aligned_alloc(kLargeBlock, size);
  if (!block) throw std::bad_alloc();
  ::madvise(block, size, MADV_HUGEPAGE);
  return block;
}

void freeLargeBlock(void* block, std::size_t bytes) {
  BlockCache& c = cache();
  std::lock_guard lock(c.mutex);
  c.free.emplace(rounded(bytes), block);
}

void trimCachedBlocks(std::size_t keepOfASize) {
  BlockCache& c = cache();
  std::lock_guard lock(c.mutex);
  for (auto it = c.free.begin(); it != c.free.end();) {
    if (c.free.count(it->first) > keepOfASize) {
      std::free(it->second);
      it = c.free.erase(it);
    } else {
      ++it;
    }
  }
}

void releaseCachedBlocks() {
  BlockCache& c = cache();
  std::lock_guard lock(c.mutex);
  for (auto& [size, block] : c.free) std::free(block);
  c.free.clear();
}

}  // namespace topovol
