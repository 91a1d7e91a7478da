// Fuzzes OpenVDB input: the bytes as a .vdb file, read as `analyze` reads it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>

#include "tests/fuzz/fuzz_input.h"
#include "topology/input/input.h"
#include "topology/topology.h"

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

// The harness runs on a machine of 64 MiB: a well-formed grid in a box of more than about a
// million voxels is refused by the memory check, instead of densified (the corpus grows into such
// grids, and at 10 M voxels each they slowed the run to a few hundred inputs a second).
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setenv("TOPOVOL_MEMORY_LIMIT", std::to_string(std::size_t{64} << 20).c_str(), 0);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    topovol::VolumeFileOptions options;
    options.work = {topovol::topologyBytesPerVoxel(topovol::MeshConvention::Freudenthal), "its tree"};  // as analyze loads it
    topovol::loadVolumeFile(topovol::fuzz::asFile("f.vdb", data, size), options);
  } catch (const topovol::InputError&) {
  }
  return 0;
}
