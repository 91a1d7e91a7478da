// What the volume-file harnesses share: the memory they may use and loading as `analyze` loads.
#pragma once

#include <cstdlib>
#include <string>

#include "topology/input/input.h"
#include "topology/topology.h"

namespace topovol::fuzz {

// The harness runs on a machine of 64 MiB: a well-formed volume of more than about a million
// voxels is refused by the memory check, instead of read (the corpus grows into such files, and at
// 10 M voxels each they slow the run to a few hundred inputs a second).
inline void limitMemory() { setenv("TOPOVOL_MEMORY_LIMIT", std::to_string(std::size_t{64} << 20).c_str(), 0); }

// Reads the file as `analyze` does (counting its tree in the memory check); bad input only throws
// InputError.
inline void loadAsAnalyze(const std::string& path) {
  try {
    VolumeFileOptions options;
    options.work = {topologyBytesPerVoxel(MeshConvention::Freudenthal), "its tree"};
    loadVolumeFile(path, options);
  } catch (const InputError&) {
  }
}

}  // namespace topovol::fuzz
