// The structure of an OpenVDB file checked before OpenVDB reads it: the magic number, a format
// version TopoVol knows, and every length and grid position inside the file, so that a truncated
// or corrupt file is refused without a read past its end or a huge allocation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace topovol {

struct VdbGridEntry {
  std::string name, type;      // the name without OpenVDB's suffix that makes names unique
  std::string parent;          // the grid whose tree an instance grid shares, or empty
  int64_t descriptor = 0;      // where its descriptor (name, type, positions) begins
  int64_t begin = 0, end = 0;  // the grid's bytes in the file
};

// The grids a file holds, in file order; throws InputError naming the file and what is wrong.
std::vector<VdbGridEntry> checkVdbFile(const std::string& path);

}  // namespace topovol
