// Files shipped beside the binary, found from /proc/self/exe.
#include "src/resources.h"

#include <filesystem>

namespace topovol {

namespace fs = std::filesystem;

std::string resourceDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path dir = exe.parent_path().parent_path() / "share" / "topovol";
  return fs::is_directory(dir, ec) ? dir.string() : std::string();
}

std::string sceneArgument(const std::string& argument) {
  std::error_code ec;
  if (argument.empty() || fs::exists(argument, ec) || argument.find('/') != std::string::npos) return argument;
  const std::string dir = resourceDir();
  if (dir.empty()) return argument;
  const fs::path bundled = fs::path(dir) / "scenes" / (argument + ".json");
  return fs::is_regular_file(bundled, ec) ? bundled.string() : argument;
}

std::string blenderScript() {
  const std::string dir = resourceDir();
  return dir.empty() ? std::string() : (fs::path(dir) / "blender" / "render_vdb.py").string();
}

}  // namespace topovol
