// The script's verbs: what each takes, what it does, and how it runs on the session and panels.
#include "ui/script.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string_view>

#include "render/output/output.h"
#include "render/scene/scene.h"
#include "topology/base/base.h"
#include "topology/input/input.h"
#include "topology/topology.h"
#include "ui/panels.h"
#include "ui/session.h"

namespace topovol {

// What a verb's argument must be; checked when the script is read.
enum class Takes { Nothing, Text, Choice, ColorMap, Numbers, SegmentId, Fraction, Degrees, Count, Factor };

struct ScriptContext {
  Session& session;
  Panels* panels;          // null without a window
  std::string screenshot;  // set by the screenshot step
  bool quit = false;
};

struct ScriptVerb {
  std::string_view name;
  std::string_view arguments;  // as documented; for Choice the words allowed, for Numbers one word a number
  std::string_view help;
  Takes takes;
  bool needsScene;
  bool (*run)(ScriptContext&, const ScriptStep&);  // false while it waits: run again next frame
};

namespace {

Panels& window(ScriptContext& c, const ScriptStep& s) {
  if (!c.panels) throw InputError(std::string(s.verb->name) + " needs the window");
  return *c.panels;
}

uint32_t segmentId(ScriptContext& c, const ScriptStep& s) {
  const uint32_t id = uint32_t(s.numbers[0]);
  if (id >= c.session.segmentCount()) throw InputError("segment " + s.argument + " does not exist");
  return id;
}

bool edited(ScriptContext& c) {
  c.session.changed();
  return true;
}

void editGroupNamed(Session& s, const std::string& name) {  // made if there is none
  auto g =
      std::find_if(s.scene.groups.begin(), s.scene.groups.end(), [&](const SegmentGroup& x) { return x.name == name; });
  s.editing = name == "default"           ? GroupId()
              : g != s.scene.groups.end() ? GroupId::group(size_t(g - s.scene.groups.begin()))
                                          : addGroup(s.scene, name);
}

void clickTreeArc(ScriptContext& c, const ScriptStep& s, bool ctrl) {
  Panels& p = window(c, s);
  const Segment segment = c.session.segmentation->segments[segmentId(c, s)];
  if (!p.tree.arcMiddle(segment)) throw InputError("segment " + s.argument + " is not drawn");
  p.pointer.click(
      [&p, segment] {
        return p.tree.arcMiddle(segment).value_or(std::array<float, 2>{0, 0});
      },
      false, ctrl);
}

// Clicks the image at pixel (X, Y) once it shows the latest change (so that the click picks in it).
bool clickImage(ScriptContext& c, const ScriptStep& s, bool ctrl) {
  Panels& p = window(c, s);
  if (!c.session.imageCurrent()) return false;
  const std::array<float, 2> at{float(s.numbers[0]), float(s.numbers[1])};
  p.pointer.click([at] { return at; }, false, ctrl);
  return true;
}

void clickTransferFunction(ScriptContext& c, const ScriptStep& s, bool right) {
  Panels& p = window(c, s);
  const double value = s.numbers[0], opacity = s.numbers[1];
  p.pointer.click([&p, value, opacity] { return p.transferFunctions.screenAt(value, opacity); }, right, false);
}

// The verbs, in the order the reference lists them.
const std::array<ScriptVerb, 38> kVerbs{{
    {"open", "PATH", "open a scene (.json) or volume file (in the background)", Takes::Text, false,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.open(s.argument), true; }},
    {"tree", "join|split|contour", "compute that tree (in the background)", Takes::Choice, true,
     [](ScriptContext& c, const ScriptStep& s) {
       TreeType type;
       parseTreeType(s.argument, type);
       return c.session.setTree(type, c.session.scene.mesh), true;
     }},
    {"mesh", "freudenthal|trilinear", "recompute the tree on that mesh (in the background)", Takes::Choice, true,
     [](ScriptContext& c, const ScriptStep& s) {
       MeshConvention mesh;
       parseMeshConvention(s.argument, mesh);
       return c.session.setTree(c.session.scene.tree, mesh), true;
     }},
    {"threshold", "FRACTION", "re-simplify at this fraction of the value range", Takes::Fraction, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.setThreshold(s.numbers[0]), true; }},
    {"segments", "N", "re-simplify at the threshold leaving about N segments", Takes::Count, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.setSegmentCount(size_t(s.numbers[0])), true; }},
    {"orbit", "DEGREES", "turn the camera about the up axis through the target", Takes::Degrees, true,
     [](ScriptContext& c, const ScriptStep& s) {
       orbit(*c.session.scene.camera, s.numbers[0], 0);
       return c.session.moved(), true;
     }},
    {"zoom", "FACTOR", "move the camera towards the target (below 1) or away (above 1)", Takes::Factor, true,
     [](ScriptContext& c, const ScriptStep& s) {
       zoom(*c.session.scene.camera, s.numbers[0]);
       return c.session.moved(), true;
     }},
    {"hide", "ID", "hide a segment", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.setHidden(segmentId(c, s), true), true; }},
    {"show", "ID", "show a hidden segment", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.setHidden(segmentId(c, s), false), true; }},
    {"select", "ID", "select a segment in the tree widget (the image shows the selection)", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.select(segmentId(c, s), false), true; }},
    {"select-add", "ID", "add a segment to the selection, or take it out", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.select(segmentId(c, s), true), true; }},
    {"clear-selection", "", "select nothing (the image shows every segment not hidden)", Takes::Nothing, true,
     [](ScriptContext& c, const ScriptStep&) { return c.session.clearSelection(), true; }},
    {"function", "NAME", "edit the transfer function of group NAME (made if new; default: the default)", Takes::Text,
     true,
     [](ScriptContext& c, const ScriptStep& s) {
       editGroupNamed(c.session, s.argument);
       return edited(c);
     }},
    {"name", "NAME", "rename the edited group (not the default)", Takes::Text, true,
     [](ScriptContext& c, const ScriptStep& s) {
       if (!renameGroup(c.session.scene, c.session.editing, s.argument))
         throw InputError(c.session.editing.isDefault() ? "the default function has no group to rename"
                                                        : "another group is named '" + shortText(s.argument) + "'");
       return edited(c);
     }},
    {"assign", "ID", "give a segment the edited transfer function", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) {
       assignSegments(c.session.scene, c.session.editing, {segmentId(c, s)});
       return edited(c);
     }},
    {"colormap", "NAME", "the edited transfer function's colour map", Takes::ColorMap, true,
     [](ScriptContext& c, const ScriptStep& s) {
       const auto& range = c.session.data.topology.valueRange;
       setColorMap(c.session.editedTransferFunction(), s.argument, range[0], range[1]);
       return edited(c);
     }},
    {"opacity", "VALUE ALPHA", "add an opacity point to the edited transfer function", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) {
       addOpacityPoint(c.session.editedTransferFunction(), s.numbers[0], s.numbers[1]);
       return edited(c);
     }},
    {"undo", "", "undo the last edit of groups, hidden segments, selection or transfer functions", Takes::Nothing, true,
     [](ScriptContext& c, const ScriptStep&) { return c.session.undo(), true; }},
    {"redo", "", "redo what undo undid", Takes::Nothing, true,
     [](ScriptContext& c, const ScriptStep&) { return c.session.redo(), true; }},
    {"boundary", "voxel|exact", "the segment boundary rule", Takes::Choice, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.setBoundary(s.argument == "exact"), true; }},
    {"classification", "point|preintegrated", "how a step is classified", Takes::Choice, true,
     [](ScriptContext& c, const ScriptStep& s) {
       c.session.setClassification(s.argument == "preintegrated");
       return true;
     }},
    {"mode", "march|path", "render by marching or by path tracing", Takes::Choice, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.setMode(s.argument == "path"), true; }},
    {"sky-map", "PATH", "light paths by this EXR environment map (\"gradient\": the sky's two colours)", Takes::Text,
     true,
     [](ScriptContext& c, const ScriptStep& s) {
       return c.session.setSkyMap(s.argument == "gradient" ? "" : s.argument), true;
     }},
    {"opacity-axis", "TOP", "the opacity at the top of the transfer-function editor (zoom)", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) {
       window(c, s).transferFunctions.axisTop = std::clamp(float(s.numbers[0]), 1e-3f, 1.0f);
       return true;
     }},
    {"drag", "DX DY", "drag over the image from its centre (orbits the camera)", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) {
       const std::array<float, 2> centre{float(c.session.imageSize[0]) / 2, float(c.session.imageSize[1]) / 2};
       const std::array<float, 2> to{centre[0] + float(s.numbers[0]), centre[1] + float(s.numbers[1])};
       window(c, s).pointer.drag([centre] { return centre; }, [to] { return to; });
       return true;
     }},
    {"tf-click", "VALUE ALPHA", "click in the transfer-function editor", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) { return clickTransferFunction(c, s, false), true; }},
    {"tf-right-click", "VALUE ALPHA", "right-click in the transfer-function editor", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) { return clickTransferFunction(c, s, true), true; }},
    {"tf-drag", "V0 A0 V1 A1", "drag in the editor from (V0, A0) to (V1, A1)", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) {
       Panels& p = window(c, s);
       const double v0 = s.numbers[0], a0 = s.numbers[1], v1 = s.numbers[2], a1 = s.numbers[3];
       p.pointer.drag([&p, v0, a0] { return p.transferFunctions.screenAt(v0, a0); },
                      [&p, v1, a1] { return p.transferFunctions.screenAt(v1, a1); });
       return true;
     }},
    {"tree-click", "ID", "click a segment's line in the tree widget", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) { return clickTreeArc(c, s, false), true; }},
    {"tree-ctrl-click", "ID", "ctrl-click a segment's line in the tree widget", Takes::SegmentId, true,
     [](ScriptContext& c, const ScriptStep& s) { return clickTreeArc(c, s, true), true; }},
    {"image-click", "X Y", "click the image at pixel (X, Y), off the panels: selects the segment seen there",
     Takes::Numbers, true, [](ScriptContext& c, const ScriptStep& s) { return clickImage(c, s, false); }},
    {"image-ctrl-click", "X Y", "ctrl-click the image: adds the segment seen there to the selection", Takes::Numbers,
     true, [](ScriptContext& c, const ScriptStep& s) { return clickImage(c, s, true); }},
    {"tree-wheel", "NOTCHES", "turn the mouse wheel over the tree widget (up: zoom in)", Takes::Numbers, true,
     [](ScriptContext& c, const ScriptStep& s) {
       Panels& p = window(c, s);
       p.pointer.wheel([&p] { return p.tree.middle(); }, float(s.numbers[0]));
       return true;
     }},
    {"wait-passes", "N", "refine to N passes (the scene's pass count) and wait for them", Takes::Count, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.waitPasses(int(s.numbers[0])); }},
    {"screenshot", "FILE", "the whole window (panels and image), .png", Takes::Text, false,
     [](ScriptContext& c, const ScriptStep& s) {
       window(c, s);
       c.screenshot = s.argument;
       return true;
     }},
    {"save-image", "FILE", "the rendered image alone, .png or .exr", Takes::Text, true,
     [](ScriptContext& c, const ScriptStep& s) { return writeImage(c.session.frame().image, s.argument), true; }},
    {"save-scene", "FILE", "the session as a scene file that `topovol render` reads", Takes::Text, true,
     [](ScriptContext& c, const ScriptStep& s) { return c.session.saveSceneTo(s.argument), true; }},
    {"quit", "", "close the window (added after the last step if missing)", Takes::Nothing, false,
     [](ScriptContext& c, const ScriptStep&) { return c.quit = true; }},
}};

const ScriptVerb* findVerb(std::string_view name) {
  for (const ScriptVerb& v : kVerbs)
    if (v.name == name) return &v;
  return nullptr;
}

int numberCount(const ScriptVerb& v) {
  switch (v.takes) {
    case Takes::Numbers:
      return int(std::count(v.arguments.begin(), v.arguments.end(), ' ')) + 1;
    case Takes::SegmentId:
    case Takes::Fraction:
    case Takes::Degrees:
    case Takes::Count:
    case Takes::Factor:
      return 1;
    default:
      return 0;
  }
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

bool readNumbers(const std::string& text, int count, std::vector<double>& out) {
  std::istringstream in(text);
  out.assign(size_t(count), 0);
  for (double& x : out)
    if (!(in >> x) || !std::isfinite(x)) return false;
  return (in >> std::ws).eof();
}

bool choiceAllowed(std::string_view choices, std::string_view word) {
  for (size_t start = 0; start <= choices.size();) {
    const size_t end = std::min(choices.find('|', start), choices.size());
    if (choices.substr(start, end - start) == word) return true;
    start = end + 1;
  }
  return false;
}

// What is wrong with a step's argument, or "" if nothing; fills step.numbers.
std::string checkArgument(ScriptStep& step) {
  const ScriptVerb& v = *step.verb;
  const std::string name(v.name);
  const int count = numberCount(v);
  if (v.takes == Takes::Nothing) return step.argument.empty() ? "" : name + " takes nothing";
  if (count > 0 && !readNumbers(step.argument, count, step.numbers))
    return name + (count == 1 ? " needs a number" : " needs " + std::to_string(count) + " numbers") + " (" +
           std::string(v.arguments) + ")";
  if (step.argument.empty()) return name + " needs " + std::string(v.arguments);
  const double first = count > 0 ? step.numbers[0] : 0;
  switch (v.takes) {
    case Takes::Choice:
      return choiceAllowed(v.arguments, step.argument) ? "" : name + " needs one of " + std::string(v.arguments);
    case Takes::ColorMap: {
      const auto& maps = colorMapNames();
      if (std::find(maps.begin(), maps.end(), step.argument) != maps.end()) return "";
      std::string known;
      for (const std::string& m : maps) known += (known.empty() ? "" : ", ") + m;
      return "unknown colour map '" + step.argument.substr(0, 40) + "' (" + known + ")";
    }
    case Takes::SegmentId:
      return wholeNumber(step.argument, UINT32_MAX)
                 ? ""
                 : name + " needs a segment id, a whole number (got '" + step.argument.substr(0, 40) + "')";
    case Takes::Fraction:
      return first >= 0 && first <= 1 ? "" : name + " needs a fraction of the value range, from 0 to 1";
    case Takes::Degrees:
      return std::abs(first) <= 1e6 ? "" : name + " needs degrees from -1e6 to 1e6";
    case Takes::Factor:
      return first >= 1e-3 && first <= 1e3 ? "" : name + " needs a factor from 0.001 to 1000";
    case Takes::Count:
      return wholeNumber(step.argument, 1 << 16) && first >= 1 ? "" : name + " needs a whole number from 1 to 65536";
    default:
      return "";
  }
}

}  // namespace

std::vector<ScriptStep> readScript(const std::string& path) {
  checkRegularFile(path, "script");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the script");
  std::vector<ScriptStep> steps;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string verb;
    if (!(words >> verb) || verb[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    ScriptStep step;
    step.line = number;
    step.verb = findVerb(verb);
    if (!step.verb) {
      std::string known;
      for (const ScriptVerb& v : kVerbs) known += (known.empty() ? "" : ", ") + std::string(v.name);
      throw InputError(where + "unknown step '" + verb.substr(0, 40) + "' (" + known + ")");
    }
    std::getline(words >> std::ws, step.argument);
    while (!step.argument.empty() && std::isspace(static_cast<unsigned char>(step.argument.back())))
      step.argument.pop_back();
    if (const std::string wrong = checkArgument(step); !wrong.empty()) throw InputError(where + wrong);
    steps.push_back(std::move(step));
  }
  if (steps.empty() || steps.back().verb->name != "quit") steps.push_back({findVerb("quit"), "", {}, 0});
  return steps;
}

std::string scriptReference() {
  std::string out;
  for (const ScriptVerb& v : kVerbs) {
    std::string head = "  ";
    head.append(v.name);
    if (!v.arguments.empty()) head.append(" ").append(v.arguments);
    head.resize(std::max<size_t>(head.size() + 2, 30), ' ');
    out.append(head).append(v.help);
    if (v.takes == Takes::ColorMap)
      for (size_t i = 0; i < colorMapNames().size(); ++i) out.append(i ? ", " : " (").append(colorMapNames()[i]);
    out.append(v.takes == Takes::ColorMap ? ")\n" : "\n");
  }
  return out;
}

std::string ScriptRunner::run(Session& session, Panels* panels) {
  ScriptContext context{session, panels, "", false};
  while (running()) {
    const ScriptStep& s = steps_[next_];
    const bool waiting =
        session.busy() || (panels && (panels->pointer.busy() || (session.loaded() && !panels->drawnFor(session))));
    if (waiting) return "";
    const std::string where = path_ + ":" + std::to_string(s.line) + ": " + std::string(s.verb->name) + ": ";
    if (s.verb->needsScene && !session.loaded())
      throw InputError(where + "no scene is open" + (session.loadError.empty() ? "" : " (" + session.loadError + ")"));
    try {
      if (!s.verb->run(context, s)) return "";
    } catch (const InputError& e) {
      throw InputError(where + e.what());
    }
    quit_ = context.quit;
    if (!quit_) ++next_;
    if (!context.screenshot.empty()) return context.screenshot;
  }
  return "";
}

}  // namespace topovol
