// Temporary-file-and-rename output.
#include "topology/atomic_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "topology/volume.h"

namespace topovol {

namespace {
std::filesystem::path folderOf(const std::filesystem::path& target) {
  return target.has_parent_path() ? target.parent_path() : std::filesystem::path(".");
}
}  // namespace

void checkOutputPath(const std::string& path) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError("an output file name is empty");
  if (fs::is_directory(path)) throw InputError(path + ": is a folder, not a file");
  const fs::path folder = folderOf(path);
  if (!fs::is_directory(folder)) throw InputError(path + ": folder " + folder.string() + " does not exist");
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  namespace fs = std::filesystem;
  checkOutputPath(path);
  const fs::path target(path);
  const fs::path folder = folderOf(target);
  const fs::path temp =
      folder / ("." + target.filename().string() + ".tmp" + std::to_string(static_cast<long>(::getpid())));
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(path + ": cannot create a file in " + folder.string() + ": " + std::strerror(errno));
      write(out);
      out.flush();
      if (!out) throw InputError(path + ": write failed: " + std::strerror(errno));
    }
    std::error_code ec;
    fs::rename(temp, target, ec);
    if (ec) throw InputError(path + ": cannot replace the file: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    fs::remove(temp, ignored);
    throw;
  }
}

}  // namespace topovol
