#include "ui/viewer_script.h"

#include <fstream>
#include <set>
#include <sstream>

#include "topology/tree_types.h"
#include "topology/volume.h"

namespace topovol {

std::vector<ScriptStep> readViewerScript(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the script");
  const std::set<std::string> withNumber{"orbit", "hide", "show", "wait-passes", "threshold", "select", "select-add"}, withFile{"screenshot", "save-image", "save-scene"};
  std::vector<ScriptStep> steps;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    ScriptStep step;
    if (!(words >> step.verb) || step.verb[0] == '#') continue;
    words >> step.argument;
    auto fail = [&](const std::string& what) {
      throw InputError(path + ":" + std::to_string(number) + ": " + what);
    };
    if (withNumber.count(step.verb)) {
      std::istringstream number_(step.argument);
      double x;
      if (!(number_ >> x) || !number_.eof()) fail(step.verb + " needs a number");
    } else if (withFile.count(step.verb)) {
      if (step.argument.empty()) fail(step.verb + " needs a file");
    } else if (step.verb == "tree") {
      TreeType type;
      if (!parseTreeType(step.argument, type)) fail("tree needs join, split or contour");
    } else if (step.verb != "quit" && step.verb != "clear-selection") {
      fail("unknown step '" + step.verb + "' (orbit, hide, show, threshold, tree, select, select-add, clear-selection, wait-passes, screenshot, save-image, save-scene, quit)");
    }
    steps.push_back(step);
  }
  return steps;
}

}  // namespace topovol
