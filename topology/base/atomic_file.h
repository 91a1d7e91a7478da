// Writing output files so that a failure or an interruption never leaves a partial file nor
// destroys an old one: each output is written to a temporary file beside it, flushed to disk, and
// only then renamed over its target.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace topovol {

// A file name's extension in lower case, with its dot (".exr"), or "" without one.
std::string lowercaseExtension(const std::string& path);

// Throws InputError unless `path` could be written: its folder exists, and it is not a folder, a
// symbolic link or a device (which renaming over would replace). Commands call it before long
// work so a typo fails at once.
void checkOutputPath(const std::string& path);

// Throws InputError if an output is one of the inputs (it would be destroyed) or two outputs are
// the same file. Empty names are skipped.
void checkOutputsApart(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs);

// A temporary file ".NAME.tmpPID" beside `target`, removed unless committed. Making one
// first removes the target's temporary files that a killed run left (their process is gone).
class TemporaryFile {
 public:
  explicit TemporaryFile(const std::string& target);
  ~TemporaryFile();
  TemporaryFile(const TemporaryFile&) = delete;
  TemporaryFile& operator=(const TemporaryFile&) = delete;

  const std::string& path() const { return temp_; }
  // Flushes the written file to disk (fsync). Throws InputError naming the target if that fails,
  // Cancelled if the process was interrupted (see interrupt()).
  void sync() const;
  // Renames the synced file over the target. Throws InputError naming the target if that fails.
  void rename();

 private:
  std::string target_, temp_;
  bool renamed_ = false;
};

// Outputs of one command, written all or none: add() each, then commit() writes every one to its
// temporary file and, only when all are written and synced, renames them all into place. A failure
// or an interruption before the renames leaves every existing target untouched.
class OutputBatch {
 public:
  using Writer = std::function<void(std::ostream&)>;
  // Checks `path` at once (checkOutputPath); the writer runs in commit().
  void add(const std::string& path, Writer write);
  void commit();

 private:
  std::vector<std::pair<std::string, Writer>> outputs_;
};

// One output, written as an OutputBatch of one.
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace topovol
