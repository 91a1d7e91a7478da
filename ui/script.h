// The window's scripted mode, for tests and demos: one step a line, each run when the work before
// it is done. One table of verbs (script.cpp) parses the steps, runs them and documents them
// (scriptReference in viewer.h, shown by `topovol view --help`).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ui/viewer.h"

namespace topovol {

struct Panels;
struct Session;
struct ScriptVerb;

struct ScriptStep {
  const ScriptVerb* verb = nullptr;
  std::string argument;         // as written, surrounding blanks trimmed
  std::vector<double> numbers;  // the argument's numbers, for verbs that take numbers
  int line = 0;
};

// Reads a script; throws InputError naming the file and line for an unknown verb or a missing or
// malformed argument. Blank lines and lines starting with # are skipped; a quit is added at the end.
std::vector<ScriptStep> readScript(const std::string& path);

class ScriptRunner {
 public:
  ScriptRunner() = default;  // no script: the window is interactive
  explicit ScriptRunner(const std::string& path) : path_(path), steps_(readScript(path)) {}

  bool scripted() const { return !steps_.empty(); }
  bool running() const { return next_ < steps_.size() && !quit_; }
  bool quit() const { return quit_; }

  // Runs the steps that can run now: each waits for the background work, the scripted mouse and
  // the panels' first drawing of a newly opened scene. Returns a file to save a screenshot of this
  // frame to, or "". Without `panels` (no window) mouse steps and screenshots are refused. Throws
  // InputError naming the script's line for a step that cannot run.
  std::string run(Session& session, Panels* panels);

 private:
  std::string path_;
  std::vector<ScriptStep> steps_;
  size_t next_ = 0;
  bool quit_ = false;
};

}  // namespace topovol
