// Fuzzes OpenVDB input: the bytes as a .vdb file, read as `analyze` reads it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>

#include "tests/fuzz/fuzz_input.h"
#include "tests/fuzz/fuzz_volume.h"

// A corrupt chunk length inside a grid's compressed data makes OpenVDB ask `new` for exabytes: the
// release build gets bad_alloc and reports the file, but AddressSanitizer's `new` aborts and
// libFuzzer counts any allocation beyond its limit as a finding. This harness's own `new` throws
// bad_alloc for anything beyond 1 GiB (no input here is that large), so that the reader runs under
// AddressSanitizer as it runs in the release build.
namespace {
constexpr std::size_t kMostBytes = std::size_t{1} << 30;
void* allocate(std::size_t size) {
  if (size > kMostBytes) throw std::bad_alloc();
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return size > kMostBytes ? nullptr : std::malloc(size ? size : 1); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return operator new(size, std::nothrow); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  topovol::fuzz::limitMemory();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  topovol::fuzz::loadAsAnalyze(topovol::fuzz::asFile("f.vdb", data, size));
  return 0;
}
