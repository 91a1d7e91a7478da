#include "ui/viewer_script.h"

#include <cctype>
#include <fstream>
#include <map>
#include <sstream>

#include "topology/tree_types.h"
#include "topology/volume.h"

namespace topovol {

namespace {

// What each verb takes after it.
enum class Takes { Nothing, Number, TwoNumbers, Word };

const std::map<std::string, Takes>& verbs() {
  static const std::map<std::string, Takes> v{
      {"orbit", Takes::Number},      {"hide", Takes::Number},         {"show", Takes::Number},
      {"wait-passes", Takes::Number}, {"threshold", Takes::Number},   {"select", Takes::Number},
      {"select-add", Takes::Number}, {"assign", Takes::Number},       {"opacity", Takes::TwoNumbers},
      {"screenshot", Takes::Word},   {"save-image", Takes::Word},     {"save-scene", Takes::Word},
      {"open", Takes::Word},         {"tree", Takes::Word},           {"function", Takes::Word},
      {"colormap", Takes::Word},     {"clear-selection", Takes::Nothing}, {"quit", Takes::Nothing}};
  return v;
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
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the script");
  std::vector<ScriptStep> steps;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    ScriptStep step;
    if (!(words >> step.verb) || step.verb[0] == '#') continue;
    std::getline(words >> std::ws, step.argument);
    while (!step.argument.empty() && std::isspace(static_cast<unsigned char>(step.argument.back()))) step.argument.pop_back();
    auto fail = [&](const std::string& what) {
      throw InputError(path + ":" + std::to_string(number) + ": " + what);
    };
    const auto verb = verbs().find(step.verb);
    if (verb == verbs().end()) {
      std::string known;
      for (const auto& [name, takes] : verbs()) known += (known.empty() ? "" : ", ") + name;
      fail("unknown step '" + step.verb + "' (" + known + ")");
    }
    switch (verb->second) {
      case Takes::Nothing:
        if (!step.argument.empty()) fail(step.verb + " takes nothing");
        break;
      case Takes::Number:
        if (!numbers(step.argument, 1)) fail(step.verb + " needs a number");
        break;
      case Takes::TwoNumbers:
        if (!numbers(step.argument, 2)) fail(step.verb + " needs two numbers");
        break;
      case Takes::Word:
        if (step.argument.empty()) fail(step.verb + " needs an argument");
        break;
    }
    TreeType type;
    if (step.verb == "tree" && !parseTreeType(step.argument, type)) fail("tree needs join, split or contour");
    steps.push_back(step);
  }
  return steps;
}

}  // namespace topovol
