// std::vector for arrays with one element per voxel. Large blocks are backed by transparent huge
// pages and, once freed, kept for the next large array: on the virtual machines we run on, the
// kernel's zeroing of fresh pages cost more than the sweeps themselves. releaseCachedBlocks()
// hands the kept blocks back.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace topovol {

// Blocks of at least this many bytes go through the cache.
constexpr std::size_t kLargeBlock = std::size_t(2) << 20;

void* allocateLargeBlock(std::size_t bytes);
void freeLargeBlock(void* block, std::size_t bytes);
// Returns every cached free block to the system; call after a pipeline's last stage.
void releaseCachedBlocks();
// Returns the cached free blocks to the system but `keepOfASize` of each size: between stages of
// a pipeline, where the next reuses a few arrays and every block kept is resident memory.
void trimCachedBlocks(std::size_t keepOfASize);

template <class T> struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U> HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    return static_cast<T*>(bytes < kLargeBlock ? ::operator new(bytes) : allocateLargeBlock(bytes));
  }
  void deallocate(T* p, std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kLargeBlock)
      ::operator delete(p);
    else
      freeLargeBlock(p, bytes);
  }
  template <class U> bool operator==(const HugePageAllocator<U>&) const { return true; }
};

template <class T> using LargeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace topovol
