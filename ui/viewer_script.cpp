// Reading viewer scripts: one verb and argument a line, checked as read.
#include "ui/viewer_script.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "topology/input/volume.h"
#include "topology/tree_types.h"

namespace topovol {

namespace {

// What each verb takes after it: a word, or this many numbers (0: nothing).
constexpr int kWord = -1;

const std::map<std::string, int>& verbs() {
  static const std::map<std::string, int> v{{"orbit", 1},
                                            {"hide", 1},
                                            {"show", 1},
                                            {"wait-passes", 1},
                                            {"threshold", 1},
                                            {"select", 1},
                                            {"select-add", 1},
                                            {"assign", 1},
                                            {"opacity", 2},
                                            {"opacity-axis", 1},
                                            {"drag", 2},
                                            {"tf-click", 2},
                                            {"tf-right-click", 2},
                                            {"tf-drag", 4},
                                            {"tree-click", 1},
                                            {"tree-ctrl-click", 1},
                                            {"screenshot", kWord},
                                            {"save-image", kWord},
                                            {"save-scene", kWord},
                                            {"open", kWord},
                                            {"tree", kWord},
                                            {"mesh", kWord},
                                            {"function", kWord},
                                            {"colormap", kWord},
                                            {"boundary", kWord},
                                            {"clear-selection", 0},
                                            {"quit", 0}};
  return v;
}

// A whole number from 0 to `most`, digits only ("2.5", "3e30" and "-1" are not).
bool wholeNumber(const std::string& text, uint64_t most) {
  if (text.empty() || text.size() > 19) return false;
  uint64_t x = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    x = x * 10 + uint64_t(c - '0');
  }
  return x <= most;
}

bool numbers(const std::string& text, int count) {
  std::istringstream in(text);
  double x;
  for (int i = 0; i < count; ++i)
    if (!(in >> x)) return false;
  return (in >> std::ws).eof();
}

}  // namespace

std::vector<ScriptStep> readViewerScript(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::is_directory(status)) throw InputError(path + ": is a folder, not a script");
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw InputError(path + ": is not a regular file (a FIFO or a device?)");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the script");
  std::vector<ScriptStep> steps;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    ScriptStep step;
    if (!(words >> step.verb) || step.verb[0] == '#') continue;
    std::getline(words >> std::ws, step.argument);
    while (!step.argument.empty() && std::isspace(static_cast<unsigned char>(step.argument.back())))
      step.argument.pop_back();
    auto fail = [&](const std::string& what) { throw InputError(path + ":" + std::to_string(number) + ": " + what); };
    const auto verb = verbs().find(step.verb);
    if (verb == verbs().end()) {
      std::string known;
      for (const auto& [name, takes] : verbs()) known += (known.empty() ? "" : ", ") + name;
      fail("unknown step '" + step.verb + "' (" + known + ")");
    }
    const int takes = verb->second;
    if (takes == kWord && step.argument.empty()) fail(step.verb + " needs an argument");
    if (takes == 0 && !step.argument.empty()) fail(step.verb + " takes nothing");
    if (takes > 0 && !numbers(step.argument, takes))
      fail(step.verb + (takes == 1 ? " needs a number" : " needs " + std::to_string(takes) + " numbers"));
    TreeType type;
    if (step.verb == "tree" && !parseTreeType(step.argument, type)) fail("tree needs join, split or contour");
    MeshConvention mesh;
    if (step.verb == "mesh" && !parseMeshConvention(step.argument, mesh)) fail("mesh needs freudenthal or trilinear");
    if (step.verb == "boundary" && step.argument != "voxel" && step.argument != "exact")
      fail("boundary needs voxel or exact");
    static const std::set<std::string> idVerbs{"hide",   "show",       "select",         "select-add",
                                               "assign", "tree-click", "tree-ctrl-click"};
    if (idVerbs.count(step.verb) && !wholeNumber(step.argument, UINT32_MAX))
      fail(step.verb + " needs a segment id, a whole number (got '" + step.argument.substr(0, 40) + "')");
    if (step.verb == "wait-passes" && !(wholeNumber(step.argument, 1 << 16) && step.argument != "0"))
      fail("wait-passes needs a whole number from 1 to 65536");
    const double first = takes > 0 ? std::stod(step.argument) : 0;  // checked by numbers() above
    if (step.verb == "threshold" && !(first >= 0 && first <= 1))
      fail("threshold needs a fraction of the value range, from 0 to 1");
    if (step.verb == "orbit" && !(std::abs(first) <= 1e6)) fail("orbit needs degrees from -1e6 to 1e6");
    steps.push_back(step);
  }
  // The window quits after the last step, whether or not the script says so.
  if (steps.empty() || steps.back().verb != "quit") steps.push_back({"quit", ""});
  return steps;
}

}  // namespace topovol
