// Scene files (JSON). Every key, with its default:
//
//   volume      {"path": FILE, "dims": [X,Y,Z], "type": T, "grid": NAME, "spacing": [sx,sy,sz]}
//               or {"generate": {"name": gaussians|phantom|noise, "dims": [X,Y,Z], "type": "uint8",
//               "seed": 1, "count": 8, "noise": 0, "levels": 4}, "spacing": ...}     (required)
//   topology    {"tree": "contour", "mesh": "freudenthal"|"trilinear", "persistence": P, "relative": false}
//               (no persistence: the suggested one, see topology/threshold_choice.h)
//   transfer_function  TF for every segment in no group (default: fitted to the histogram)
//   groups      [{"name": "", "segments": [ids], "transfer_function": TF}]
//   hidden      [segment ids]
//   camera      {"eye": [x,y,z], "target": [x,y,z], "up": [0,0,1], "fov": 30}  (default: framed)
//   image       {"width": 512, "height": 512}
//   render      {"step": 1, "passes": 16, "shading": false, "termination": 0.99, "skipping": true,
//                "boundary": "exact" | "voxel", "classification": "point" | "preintegrated",
//                "background": [0,0,0],
//                "light": {"direction": [-1,-1,-1], "ambient": 0.3, "diffuse": 0.7,
//                          "specular": 0.2, "shininess": 32},
//                "mode": "march" | "path",
//                "path": {"max_bounces": 4, "density_scale": 1,
//                         "sun": {"irradiance": [2.5,2.5,2.5], "angular_radius": 0.27},
//                         "sky": {"top": [0.45,0.5,0.55], "bottom": [0.1,0.1,0.1], "strength": 1,
//                                 "rotation": 0, "visible": false}}}
//               (or "map": FILE.exr, relative to the scene's folder, instead of top and bottom)
//   TF          {"opacity": [[value, opacity], ...], "color": NAME | [[value, r, g, b], ...],
//                "color_range": [lo, hi], "g": 0, "emission": 0}   NAME: grayscale, viridis,
//                cool-warm; a named map spans color_range, by default the opacity points' values.
//                Colours are sRGB in [0, 1]; the path tracer's radiances linear (PathSettings).
//
// Any other key, a wrong type or a value out of range is an error naming the file and the key.
#include "render/scene/scene_description.h"
#include "render/scene/scene_segments.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render/scene/object_reader.h"
#include "topology/base/base.h"

namespace topovol {

using namespace scene_file;
namespace fs = std::filesystem;

namespace {

std::string resolvePath(const std::string& path, const std::string& sceneFile, const std::vector<std::string>& dirs) {
  if (fs::path(path).is_absolute()) return path;
  std::vector<fs::path> tried{fs::path(sceneFile).parent_path() / path};
  for (const std::string& d : dirs) tried.push_back(fs::path(d) / path);
  std::error_code ec;
  for (const fs::path& p : tried)
    if (fs::exists(p, ec)) return p.string();
  std::string where;
  for (const fs::path& p : tried) where += (where.empty() ? "" : ", ") + p.string();
  throw InputError(sceneFile + ": volume.path " + path + " is in none of: " + where);
}

Dims dimsFrom(ObjectReader& r, const std::string& key) {
  const std::vector<double> d = r.numbers(r.raw(key), r.keyPath(key), 3);
  Dims dims{};
  for (int i = 0; i < 3; ++i) {
    if (d[i] != std::floor(d[i]) || d[i] < 1 || d[i] > 1e9)
      r.fail(r.keyPath(key) + " must be three whole numbers >= 1");
    dims[i] = static_cast<int64_t>(d[i]);
  }
  return dims;
}

ScalarType typeFrom(ObjectReader& r, const std::string& key, const std::string& fallback) {
  ScalarType t;
  const std::string name = r.text(key, fallback);
  if (!parseScalarType(name, t)) r.fail(r.keyPath(key) + ": unknown value type '" + shortText(name) + "'");
  return t;
}

VolumeSource readVolume(ObjectReader r, const std::vector<std::string>& dirs) {
  VolumeSource v;
  if (r.has("spacing")) {
    v.spacing = r.vec3("spacing", {1, 1, 1});
    for (double s : *v.spacing)
      if (!(s > 0)) r.fail(r.keyPath("spacing") + " must be positive");
  }
  if (r.has("generate") == r.has("path")) r.fail(r.keyPath("path") + " or " + r.keyPath("generate") + ", one of them");
  if (r.has("generate")) {
    ObjectReader g = r.object("generate");
    GenerateRecipe recipe;
    recipe.name = g.text("name", recipe.name);
    const std::vector<std::string>& names = recipeNames();
    if (std::find(names.begin(), names.end(), recipe.name) == names.end()) {
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      g.fail(g.keyPath("name") + ": unknown volume '" + shortText(recipe.name) + "' (" + known + ")");
    }
    if (g.has("dims")) recipe.dims = dimsFrom(g, "dims");
    recipe.type = typeFrom(g, "type", "uint8");
    recipe.seed = static_cast<uint64_t>(g.number("seed", 1, 0, 9.007e15));
    recipe.count = g.integer("count", recipe.count, 1, 100000);
    recipe.noise = g.number("noise", 0, 0, 1);
    recipe.levels = g.integer("levels", recipe.levels, 1, 1 << 30);
    g.finish();
    v.recipe = recipe;
  } else {
    // The layout first: a mistake there is named even when the file is missing too.
    if (r.has("dims") || r.has("type")) {
      const ScalarType type = typeFrom(r, "type", "");
      if (!r.has("dims"))
        r.fail(r.keyPath("type") + " needs " + r.keyPath("dims") + " beside it (a raw file's layout)");
      v.file.layout = RawLayout{dimsFrom(r, "dims"), type};
    }
    v.file.gridName = r.text("grid", "");
    const std::string path = r.text("path", "");
    if (path.empty()) r.fail(r.keyPath("path") + " is empty");
    v.path = resolvePath(path, r.file(), dirs);
  }
  r.finish();
  return v;
}

Scene readScene(const json& doc, const std::string& file, const std::vector<std::string>& dirs) {
  ObjectReader r(doc, file, "");
  Scene s;
  s.file = file;
  s.volume = readVolume(r.object("volume"), dirs);
  if (r.has("topology")) {
    ObjectReader t = r.object("topology");
    const std::string tree = t.text("tree", "contour");
    if (!parseTreeType(tree, s.tree))
      t.fail(t.keyPath("tree") + ": unknown tree '" + tree + "' (join, split, contour)");
    const std::string mesh = t.text("mesh", "freudenthal");
    if (!parseMeshConvention(mesh, s.mesh))
      t.fail(t.keyPath("mesh") + ": unknown mesh '" + mesh + "' (freudenthal, trilinear)");
    s.relative = t.boolean("relative", false);
    s.suggestedPersistence = !t.has("persistence");
    s.persistence = t.number("persistence", 0, 0, s.relative ? 1 : 1e308);
    t.finish();
  } else
    s.suggestedPersistence = true;
  if (r.has("transfer_function")) s.defaultTransferFunction = readTransferFunction(r.object("transfer_function"));
  if (r.has("groups")) {
    const json& groups = r.raw("groups");
    if (!groups.is_array()) r.fail("groups must be an array");
    for (std::size_t i = 0; i < groups.size(); ++i) {
      ObjectReader g(groups[i], file, "groups[" + std::to_string(i) + "]");
      SegmentGroup group;
      group.name = g.text("name", "");
      group.segments = g.segmentIds("segments");
      group.transferFunction = readTransferFunction(g.object("transfer_function"));
      g.finish();
      s.groups.push_back(std::move(group));
    }
  }
  s.hidden = r.segmentIds("hidden");
  if (r.has("camera")) {
    ObjectReader c = r.object("camera");
    Camera cam;
    cam.eye = c.vec3("eye", cam.eye);
    cam.target = c.vec3("target", cam.target);
    cam.up = c.vec3("up", cam.up);
    cam.fovDegrees = c.number("fov", cam.fovDegrees, 1e-3, 179);
    c.finish();
    // Ray positions and sample numbers stay exact in double (and Embree's float rays valid) within
    // kMaxCameraCoordinate of the origin.
    for (const auto& [key, p] : {std::pair{"eye", cam.eye}, std::pair{"target", cam.target}})
      for (double x : p)
        if (std::abs(x) > kMaxCameraCoordinate)
          c.fail(c.keyPath(key) + ": " + shortNumber(x) + " is too far out (at most " +
                 shortNumber(kMaxCameraCoordinate) + " in absolute value)");
    if (cam.eye == cam.target) c.fail(c.keyPath("eye") + " and " + c.keyPath("target") + " must differ");
    // The camera's axes are normalized: each vector's length must not underflow.
    if (!(length(cam.up) > 0)) c.fail(c.keyPath("up") + " must not be zero (nor so small that its length is 0)");
    if (!(length(cross(normalized(sub(cam.target, cam.eye)), normalized(cam.up))) > 1e-9))
      c.fail(c.keyPath("up") + " must not be parallel to the view direction");
    s.camera = cam;
  }
  if (r.has("image")) {
    ObjectReader i = r.object("image");
    s.render.width = i.integer("width", s.render.width, 1, 16384);
    s.render.height = i.integer("height", s.render.height, 1, 16384);
    i.finish();
  }
  if (r.has("render")) readRender(r.object("render"), s.render);
  r.finish();
  return s;
}

}  // namespace

namespace scene_file {

TransferFunction readTransferFunction(ObjectReader r) {
  TransferFunction tf;
  const json& opacity = r.raw("opacity");
  if (!opacity.is_array()) r.fail(r.keyPath("opacity") + " must be an array of [value, opacity]");
  for (std::size_t i = 0; i < opacity.size(); ++i) {
    const auto p = r.numbers(opacity[i], r.keyPath("opacity") + "[" + std::to_string(i) + "]", 2);
    tf.opacity.push_back({p[0], p[1]});
  }
  const json& color = r.raw("color");
  if (color.is_string()) {
    tf.colorMapName = color.get<std::string>();
    std::array<double, 2> range{0, 1};
    if (!tf.opacity.empty()) range = {tf.opacity.front().value, tf.opacity.back().value};
    if (r.has("color_range")) {
      const auto c = r.numbers(r.raw("color_range"), r.keyPath("color_range"), 2);
      range = {c[0], c[1]};
    }
    if (!namedColorMap(tf.colorMapName, range[0], range[1], tf.color))
      r.fail(r.keyPath("color") + ": unknown colour map '" + tf.colorMapName + "' (grayscale, viridis, cool-warm)");
  } else if (color.is_array()) {
    for (std::size_t i = 0; i < color.size(); ++i) {
      const auto p = r.numbers(color[i], r.keyPath("color") + "[" + std::to_string(i) + "]", 4);
      tf.color.push_back({p[0], {p[1], p[2], p[3]}});
    }
  } else {
    r.fail(r.keyPath("color") + " must be a colour map name or an array of [value, r, g, b]");
  }
  tf.g = r.number("g", tf.g, -0.999, 0.999);
  tf.emission = r.number("emission", tf.emission, 0, 1e6);
  if (const std::string e = validateTransferFunction(tf); !e.empty()) r.fail(r.keyPath("") + e);
  r.finish();
  return tf;
}

json toJson(const TransferFunction& tf) {
  json t;
  t["opacity"] = json::array();
  for (const auto& p : tf.opacity) t["opacity"].push_back({p.value, p.opacity});
  if (!tf.colorMapName.empty()) {
    t["color"] = tf.colorMapName;
    t["color_range"] = {tf.color.front().value, tf.color.back().value};
  } else {
    t["color"] = json::array();
    for (const auto& p : tf.color) t["color"].push_back({p.value, p.srgb[0], p.srgb[1], p.srgb[2]});
  }
  if (tf.g != 0) t["g"] = tf.g;
  if (tf.emission != 0) t["emission"] = tf.emission;
  return t;
}

}  // namespace scene_file

std::vector<std::string> dataSearchPath(const std::string& option) {
  std::vector<std::string> dirs;
  if (!option.empty()) dirs.push_back(option);
  if (const char* env = std::getenv("TOPOVOL_DATA")) {
    std::stringstream list(env);
    for (std::string dir; std::getline(list, dir, ':');)
      if (!dir.empty()) dirs.push_back(dir);
  }
  return dirs;
}

std::string checkedSkyMap(const std::string& path, const std::string& folder) {
  if (lowercaseExtension(path) != ".exr") throw InputError(shortText(path) + ": not an .exr file");
  const fs::path full = fs::path(path).is_absolute() ? fs::path(path) : fs::path(folder) / path;
  checkRegularFile(full.string(), "sky map");
  return fs::absolute(full).lexically_normal().string();
}

Scene loadScene(const std::string& path, const std::vector<std::string>& dataDirs) {
  // Only a regular file is opened: a folder cannot be read, and a FIFO or device could block.
  checkRegularFile(path, "scene file");
  std::error_code ec;
  constexpr std::uintmax_t kMaxSceneBytes = 64 << 20;
  if (fs::file_size(path, ec) > kMaxSceneBytes) throw InputError(path + ": larger than a scene file can be (64 MiB)");
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the scene file");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {  // syntax, and numbers beyond double's range (1e999)
    throw InputError(path + ": not valid JSON: " + e.what());
  }
  return readScene(doc, path, dataDirs);
}

Scene parseScene(const std::string& text, const std::string& name, const std::vector<std::string>& dataDirs) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(name + ": not valid JSON: " + e.what());
  }
  return readScene(doc, name, dataDirs);
}

namespace {

// A file's path as a saved scene names it (the volume, the sky map): relative to the scene's
// folder if it lies there, else to the first of `dataDirs` it lies under (loadScene looks for the
// volume in both), else absolute.
std::string savedPath(const std::string& input, const std::string& scenePath, const std::vector<std::string>& dataDirs) {
  const fs::path file = fs::weakly_canonical(fs::absolute(input));
  auto under = [&](const fs::path& dir) -> std::optional<std::string> {
    const fs::path relative = file.lexically_relative(fs::weakly_canonical(fs::absolute(dir)));
    if (relative.empty() || *relative.begin() == "..") return std::nullopt;
    return relative.string();
  };
  if (auto r = under(fs::absolute(scenePath).parent_path())) return *r;
  for (const std::string& dir : dataDirs)
    if (auto r = under(dir)) return *r;
  return file.string();
}

}  // namespace

void saveScene(const Scene& s, const std::string& path, const std::vector<std::string>& dataDirs) {
  json volume;
  if (s.volume.recipe) {
    const GenerateRecipe& r = *s.volume.recipe;
    volume["generate"] = {{"name", r.name},    {"dims", r.dims},   {"type", scalarTypeName(r.type)},
                          {"seed", r.seed},    {"count", r.count}, {"noise", r.noise},
                          {"levels", r.levels}};
  } else {
    volume["path"] = savedPath(s.volume.path, path, dataDirs);
    if (s.volume.file.layout) {
      volume["dims"] = s.volume.file.layout->dims;
      volume["type"] = scalarTypeName(s.volume.file.layout->type);
    }
    if (!s.volume.file.gridName.empty()) volume["grid"] = s.volume.file.gridName;
  }
  if (s.volume.spacing) volume["spacing"] = *s.volume.spacing;
  json doc = {{"volume", volume},
              {"topology",
               {{"tree", treeTypeName(s.tree)},
                {"mesh", meshConventionName(s.mesh)},
                {"persistence", s.persistence},
                {"relative", s.relative}}},
              {"transfer_function", toJson(s.defaultTransferFunction)},
              {"hidden", s.hidden},
              {"image", {{"width", s.render.width}, {"height", s.render.height}}}};
  doc["groups"] = json::array();
  for (const SegmentGroup& g : s.groups)
    doc["groups"].push_back(
        {{"name", g.name}, {"segments", g.segments}, {"transfer_function", toJson(g.transferFunction)}});
  if (s.camera)
    doc["camera"] = {
        {"eye", s.camera->eye}, {"target", s.camera->target}, {"up", s.camera->up}, {"fov", s.camera->fovDegrees}};
  doc["render"] = renderJson(s.render);
  if (!s.render.path.skyMap.empty()) doc["render"]["path"]["sky"]["map"] = savedPath(s.render.path.skyMap, path, {});
  writeFileAtomically(path, [&](std::ostream& out) { out << doc.dump(2) << '\n'; });
}

std::string segmentTransferFunctionsJson(const Scene& scene, const std::vector<GroupId>& groups,
                                         const std::vector<char>& shown) {
  json segments = json::array();
  for (uint32_t id = 0; id < groups.size(); ++id) {
    if (!shown[id]) continue;
    segments.push_back({{"id", id},
                        {"group", groupName(scene, groups[id])},
                        {"transfer_function", toJson(groupTransferFunction(scene, groups[id]))}});
  }
  return json{{"segments", segments}}.dump();
}

std::string viewJson(const Scene& scene) {
  json view{{"image", {{"width", scene.render.width}, {"height", scene.render.height}}},
            {"background", scene.render.background}};
  if (const auto& c = scene.camera)
    view["camera"] = {{"eye", c->eye}, {"target", c->target}, {"up", c->up}, {"fov", c->fovDegrees}};
  const json render = renderJson(scene.render);
  view["mode"] = render["mode"];
  view["light"] = {{"direction", scene.render.light.direction}};
  view["path"] = render["path"];
  view["path"]["g"] = scene.defaultTransferFunction.g;
  view["path"]["emission"] = scene.defaultTransferFunction.emission;
  return view.dump();
}

Scene volumeScene(const std::string& path, const VolumeFileOptions& file) {
  // (a folder: a DICOM series)
  if (!fs::is_regular_file(path) && !fs::is_directory(path)) throw InputError(path + ": no such volume file");
  Scene s;
  s.file = path;
  s.volume.path = fs::absolute(path).string();  // a saved session finds it from anywhere
  s.volume.file = file;
  s.suggestedPersistence = true;
  return s;
}

Scene loadSceneOrVolume(const std::string& path, const std::vector<std::string>& dataDirs,
                        const VolumeFileOptions& file) {
  if (fs::path(path).extension() != ".json") return volumeScene(path, file);
  if (file.layout || !file.gridName.empty())
    throw InputError(path + ": --dims, --type and --grid are for a volume file; a scene gives them in \"volume\"");
  return loadScene(path, dataDirs);
}

Volume loadSceneVolume(const Scene& s) {
  // Refused before it is read if its tree will not fit beside it.
  const WorkAfterLoad tree{topologyBytesPerVoxel(s.mesh), "its tree"};
  VolumeFileOptions file = s.volume.file;
  file.work = tree;
  Volume v = s.volume.recipe ? generateVolume(*s.volume.recipe, tree) : loadVolumeFile(s.volume.path, file);
  if (s.volume.spacing) v.spacing = *s.volume.spacing;
  return v;
}

}  // namespace topovol
