// Temporary-file-and-rename output.
#include "topology/base/atomic_file.h"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include "topology/base/error.h"
#include "topology/base/progress.h"

namespace topovol {

namespace fs = std::filesystem;

namespace {
fs::path folderOf(const fs::path& target) { return target.has_parent_path() ? target.parent_path() : fs::path("."); }

// fsync of a file or folder by name; false (with errno set) if it cannot be opened or synced.
bool syncPath(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  return ok;
}
}  // namespace

void checkOutputPath(const std::string& path) {
  if (path.empty()) throw InputError("an output file name is empty");
  std::error_code ec;
  const fs::file_status link = fs::symlink_status(path, ec);
  if (fs::is_symlink(link)) throw InputError(path + ": is a symbolic link: give the file it points to");
  if (fs::is_directory(link)) throw InputError(path + ": is a folder, not a file");
  if (fs::exists(link) && !fs::is_regular_file(link))
    throw InputError(path + ": is not a regular file (a device or a FIFO): it would be replaced");
  const fs::path folder = folderOf(path);
  if (!fs::is_directory(folder)) throw InputError(path + ": folder " + folder.string() + " does not exist");
  // Asked now, not after the work: a name the file system cannot hold (with our temporary's
  // ".NAME.tmpPID" around it), a read-only disk or folder (access() sees EROFS even for root).
  const long most = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  const size_t name = fs::path(path).filename().string().size(), temporary = name + 1 + 4 + 10;
  if (most > 0 && temporary > size_t(most))
    throw InputError(path + ": the file name is too long (" + std::to_string(name) + " characters; at most " +
                     std::to_string(size_t(most) - 15) + " here)");
  if (::access(folder.c_str(), W_OK) != 0)
    throw InputError(path + ": cannot write in folder " + folder.string() + ": " + std::strerror(errno));
}

std::string lowercaseExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

void checkOutputsApart(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
  // Compared as absolute, normalized paths, and as the same file where both exist (hard links).
  auto same = [](const std::string& a, const std::string& b) {
    std::error_code ec;
    if (fs::weakly_canonical(fs::absolute(a, ec), ec) == fs::weakly_canonical(fs::absolute(b, ec), ec)) return true;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
  };
  for (size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].empty()) continue;
    for (const std::string& in : inputs)
      if (!in.empty() && same(outputs[i], in))
        throw InputError(outputs[i] + ": is an input of this command; writing it would destroy it");
    for (size_t j = 0; j < i; ++j)
      if (!outputs[j].empty() && same(outputs[i], outputs[j])) throw InputError(outputs[i] + ": named for two outputs");
  }
}

namespace {
// Removes the temporary files of `target` that a killed run of ours left (kill -9, a crash):
// ".NAME.tmpPID" and ".NAME.tmpPID.EXT" whose process no longer exists.
void removeStaleTemporaries(const fs::path& target) {
  const std::string prefix = "." + target.filename().string() + ".tmp";
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(folderOf(target), ec)) {
    const std::string name = e.path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0 || !e.is_regular_file(ec)) continue;
    const std::string rest = name.substr(prefix.size());
    const std::string tail = rest.substr(0, rest.find('.'));  // the PID
    const std::string suffix = rest.substr(tail.size());
    if (tail.empty() || tail.size() > 9 || tail.find_first_not_of("0123456789") != std::string::npos) continue;
    if (!suffix.empty() && suffix != target.extension().string()) continue;
    const pid_t pid = pid_t(std::stol(tail));
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}
}  // namespace

TemporaryFile::TemporaryFile(const std::string& target) : target_(target) {
  checkOutputPath(target);
  const fs::path t(target);
  removeStaleTemporaries(t);
  temp_ =
      (folderOf(t) / ("." + t.filename().string() + ".tmp" + std::to_string(static_cast<long>(::getpid())))).string();
}

TemporaryFile::~TemporaryFile() {
  if (renamed_) return;
  std::error_code ignored;
  fs::remove(temp_, ignored);
}

void TemporaryFile::sync() const {
  if (!syncPath(temp_, O_RDONLY)) throw InputError(target_ + ": cannot write the file: " + std::strerror(errno));
  if (interruptSignal() != 0) throw Cancelled();
}

void TemporaryFile::rename() {
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) throw InputError(target_ + ": cannot replace the file: " + ec.message());
  renamed_ = true;
  syncPath(folderOf(target_), O_RDONLY | O_DIRECTORY);  // the new name on disk too; best effort
}

void OutputBatch::add(const std::string& path, Writer write) {
  checkOutputPath(path);
  outputs_.emplace_back(path, std::move(write));
}

void OutputBatch::commit() {
  std::vector<std::unique_ptr<TemporaryFile>> files;
  for (const auto& [path, write] : outputs_) {
    files.push_back(std::make_unique<TemporaryFile>(path));
    const std::string& temp = files.back()->path();
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot create a file beside it: " + std::strerror(errno));
    write(out);
    out.flush();
    if (!out) throw InputError(path + ": write failed: " + std::strerror(errno));
    out.close();
    if (!out) throw InputError(path + ": write failed: " + std::strerror(errno));
    files.back()->sync();
  }
  for (auto& f : files) f->rename();
  outputs_.clear();
}

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  OutputBatch batch;
  batch.add(path, write);
  batch.commit();
}

}  // namespace topovol
