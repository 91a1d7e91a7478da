// What the fuzz harnesses share: the input as a file (the readers take paths), in a folder of the
// process's own that the harness reuses.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace topovol::fuzz {

// Writes `size` bytes to NAME in the harness's folder; returns its path.
inline std::string asFile(const std::string& name, const uint8_t* data, size_t size) {
  static const std::filesystem::path folder = [] {
    auto f = std::filesystem::temp_directory_path() / ("topovol_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(f);
    return f;
  }();
  const std::string path = (folder / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace topovol::fuzz
