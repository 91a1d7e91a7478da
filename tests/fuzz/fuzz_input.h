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

// The harness's folder, made in TMPDIR (fuzz.sh points it at a tmpfs: on disk, writing the input
// took two thirds of the raw harness's time) and removed when the process exits.
inline const std::filesystem::path& inputFolder() {
  struct Folder {
    std::filesystem::path path = std::filesystem::temp_directory_path() / ("topovol_fuzz_" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

// Writes `size` bytes to NAME in the harness's folder; returns its path.
inline std::string asFile(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path& folder = inputFolder();
  const std::string path = (folder / name).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

}  // namespace topovol::fuzz
