// Scene files: every key read, defaults, paths resolved against the scene and the data search
// path, every mistake named with its file and key, and save/load round trips.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "render/scene/scene.h"
#include "topology/topology.h"

using namespace topovol;
namespace fs = std::filesystem;

namespace {

struct SceneDir {
  fs::path path = fs::temp_directory_path() / ("topovol_scene_" + std::to_string(::getpid()));
  SceneDir() { fs::create_directories(path / "data"); }
  ~SceneDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path / name) << text;
    return (path / name).string();
  }
};

const char* kMinimal = R"({
  "volume": {"generate": {"name": "phantom", "dims": [8, 8, 8]}},
  "transfer_function": {"opacity": [[0, 0], [255, 1]], "color": "viridis"}
})";

std::string errorOf(const std::string& path, const std::vector<std::string>& dirs = {}) {
  try {
    loadScene(path, dirs);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A minimal scene with `key: value` added at the top level.
std::string withTopLevel(const std::string& key, const std::string& value) {
  std::string s = kMinimal;
  return s.insert(s.find('{') + 1, "\"" + key + "\": " + value + ",");
}

}  // namespace

TEST_CASE("a minimal scene takes the documented defaults", "[scene]") {
  SceneDir dir;
  const Scene s = loadScene(dir.write("s.json", kMinimal));
  REQUIRE(s.volume.recipe);
  CHECK(s.volume.recipe->dims == Dims{8, 8, 8});
  CHECK(s.tree == TreeType::Contour);
  CHECK(s.persistence == 0);
  CHECK_FALSE(s.camera);
  CHECK(s.render.width == 512);
  CHECK(s.render.step == 1.0);
  CHECK(s.render.mode == RenderSettings::Mode::March);
  CHECK(s.render.path == PathSettings{});
  CHECK(s.defaultTransferFunction.g == 0);
  CHECK(s.defaultTransferFunction.emission == 0);
  CHECK(s.defaultTransferFunction.colorMapName == "viridis");
  CHECK(s.defaultTransferFunction.color.back().value == 255);  // the map spans the opacity points
  CHECK(loadSceneVolume(s).voxelCount() == 512);
}

// A CT's voxels are often not cubes (0.5 x 0.5 x 2 mm): without a step of its own, a scene steps
// once a voxel along the finest axis; a step given in the file or later stays.
TEST_CASE("the step defaults to the volume's finest spacing", "[scene]") {
  const std::string volume = R"("volume": {"generate": {"name": "phantom", "dims": [8, 8, 8]}, "spacing": [0.5, 0.75, 2]})";
  Scene fine = parseScene("{" + volume + "}", "fine");
  CHECK(fine.render.stepFromSpacing);
  completeScene(fine, prepareScene(fine));
  CHECK(fine.render.step == 0.5);
  Scene given = parseScene("{" + volume + R"(, "render": {"step": 2}})", "given");
  completeScene(given, prepareScene(given));
  CHECK(given.render.step == 2);
  Scene unit = parseScene(kMinimal, "unit");
  completeScene(unit, prepareScene(unit));
  CHECK(unit.render.step == 1);
}

TEST_CASE("volume paths resolve against the scene's folder, then the data path", "[scene]") {
  SceneDir dir;
  const std::string volume = (dir.path / "data" / "v_2x2x2_uint8.raw").string();
  std::ofstream(volume) << "abcdefgh";
  const std::string scene = dir.write("s.json", R"({"volume": {"path": "v_2x2x2_uint8.raw"},
      "transfer_function": {"opacity": [[0, 1]], "color": [[0, 1, 0.5, 0]]}})");
  CHECK_THAT(errorOf(scene), Catch::Contains("v_2x2x2_uint8.raw is in none of"));
  const Scene s = loadScene(scene, {(dir.path / "elsewhere").string(), (dir.path / "data").string()});
  CHECK(fs::equivalent(s.volume.path, volume));
  CHECK(loadSceneVolume(s).voxelCount() == 8);
  const std::string local =
      dir.write("t.json", R"({"volume": {"path": "data/v_2x2x2_uint8.raw", "spacing": [1, 2, 0.5]},
      "transfer_function": {"opacity": [[0, 1]], "color": "grayscale"}})");
  CHECK(loadSceneVolume(loadScene(local)).spacing == std::array<double, 3>{1, 2, 0.5});
  ::setenv("TOPOVOL_DATA", "/nowhere:/also/nowhere", 1);
  CHECK(dataSearchPath("here") == std::vector<std::string>{"here", "/nowhere", "/also/nowhere"});
  ::unsetenv("TOPOVOL_DATA");
}

TEST_CASE("mistakes name the file and the key", "[scene]") {
  SceneDir dir;
  auto check = [&](const std::string& text, const std::string& says) {
    const std::string path = dir.write("bad.json", text);
    const std::string error = errorOf(path);
    INFO(text);
    CHECK_THAT(error, Catch::Contains("bad.json") && Catch::Contains(says));
  };
  check("{not json", "not valid JSON");
  check("[1, 2]", "must be a JSON object");
  check(withTopLevel("colour", "1"), "unknown key colour");
  check(withTopLevel("camera", R"({"eye": [0, 0, 5], "target": [0, 0, 0], "zoom": 2})"), "unknown key camera.zoom");
  check(withTopLevel("camera", R"({"eye": [0, 0, 5], "target": [0, 0, 0], "fov": "wide"})"),
        "camera.fov must be a number");
  check(withTopLevel("camera", R"({"eye": [0, 0, 5], "target": [0, 0, 5]})"), "must differ");
  check(withTopLevel("camera", R"({"eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 0, 2]})"), "parallel");
  check(withTopLevel("camera", R"({"eye": [0, 0], "target": [0, 0, 0]})"), "camera.eye must be an array of 3 numbers");
  check(withTopLevel("image", R"({"width": 0})"), "image.width must be between 1 and 16384 (got 0)");
  check(withTopLevel("image", R"({"width": 2.5})"), "image.width must be a whole number");
  check(withTopLevel("render", R"({"step": -1})"), "render.step must be between");
  check(withTopLevel("render", R"({"passes": 0})"), "render.passes");
  check(withTopLevel("render", R"({"shading": 1})"), "render.shading must be true or false");
  check(withTopLevel("render", R"({"termination": 1.5})"), "render.termination must be between");
  check(withTopLevel("render", R"({"skipping": "yes"})"), "render.skipping must be true or false");
  check(withTopLevel("render", R"({"classification": "smooth"})"),
        "render.classification: 'smooth' is neither point nor preintegrated");
  check(withTopLevel("render", R"({"background": [0, 0, 2]})"), "render.background components");
  check(withTopLevel("render", R"({"light": {"direction": [0, 0, 0]}})"), "render.light.direction must not be zero");
  check(withTopLevel("render", R"({"mode": "raytrace"})"), "render.mode: 'raytrace' is neither march nor path");
  check(withTopLevel("render", R"({"path": {"max_bounces": -1}})"), "render.path.max_bounces must be between 0 and 1024");
  check(withTopLevel("render", R"({"path": {"density_scale": 0}})"), "render.path.density_scale must be between");
  check(withTopLevel("render", R"({"path": {"sun": {"irradiance": [1, -1, 1]}}})"),
        "render.path.sun.irradiance components must be between 0 and 1e6");
  check(withTopLevel("render", R"({"path": {"sun": {"angular_radius": 90}}})"), "render.path.sun.angular_radius");
  check(withTopLevel("render", R"({"path": {"sky": {"top": [1, 1]}}})"), "render.path.sky.top must be an array of 3");
  check(withTopLevel("render", R"({"path": {"sky": {"visible": 1}}})"), "render.path.sky.visible must be true or false");
  check(withTopLevel("render", R"({"path": {"bounces": 3}})"), "unknown key render.path.bounces");
  check(R"({"volume": {"generate": {"name": "phantom"}},
            "transfer_function": {"opacity": [[0, 1]], "color": "viridis", "g": 1}})",
        "transfer_function.g must be between -0.999 and 0.999");
  check(R"({"volume": {"generate": {"name": "phantom"}},
            "transfer_function": {"opacity": [[0, 1]], "color": "viridis", "emission": -1}})",
        "transfer_function.emission must be between 0 and");
  check(withTopLevel("topology", R"({"tree": "forest"})"), "topology.tree: unknown tree 'forest'");
  check(withTopLevel("topology", R"({"mesh": "tetrahedral"})"), "topology.mesh: unknown mesh 'tetrahedral'");
  check(withTopLevel("topology", R"({"persistence": 2, "relative": true})"),
        "topology.persistence must be between 0 and 1");
  check(withTopLevel("hidden", "[1, -2]"), "hidden must hold segment ids");
  check(withTopLevel("groups", R"([{"segments": [1], "transfer_function": {"opacity": [], "color": "viridis"}}])"),
        "groups[0].transfer_function.opacity has no points");
  check(withTopLevel("groups", R"([{"segments": [1], "transfer_function": {"opacity": [[0, 1]], "color": "jet"}}])"),
        "unknown colour map 'jet'");
  check(withTopLevel("groups", R"([{"segments": [1], "tf": {}}])"), "missing groups[0].transfer_function");
  check(R"({"transfer_function": {"opacity": [[0, 1]], "color": "viridis"}})", "missing volume");
  check(
      R"({"volume": {"path": "a.raw", "generate": {}}, "transfer_function": {"opacity": [[0, 1]], "color": "viridis"}})",
      "one of them");
  check(R"({"volume": {"generate": {"name": "phantom", "dims": [8, 0, 8]}},
            "transfer_function": {"opacity": [[0, 1]], "color": "viridis"}})",
        "volume.generate.dims must be three whole numbers");
  check(R"({"volume": {"generate": {"name": "phantom", "type": "uint7"}},
            "transfer_function": {"opacity": [[0, 1]], "color": "viridis"}})",
        "unknown value type 'uint7'");
  check(R"({"volume": {"generate": {"name": "phantom"}},
            "transfer_function": {"opacity": [[0, 1.5]], "color": "viridis"}})",
        "transfer_function.opacity point 0");
  CHECK_THAT(errorOf((dir.path / "missing.json").string()), Catch::Contains("missing.json"));
}

TEST_CASE("a saved scene loads back the same", "[scene]") {
  SceneDir dir;
  const std::string text = withTopLevel("groups", R"([{"name": "pocket", "segments": [3, 4],
      "transfer_function": {"opacity": [[10, 0], [80, 0.7]], "color": [[10, 1, 0, 0], [80, 0, 0, 1]], "g": 0.6, "emission": 2}}],
      "hidden": [0], "camera": {"eye": [40, -90, 30], "target": [4, 4, 4], "up": [0, 0, 1], "fov": 25},
      "image": {"width": 320, "height": 200}, "topology": {"tree": "join", "mesh": "trilinear", "persistence": 0.05, "relative": true},
      "render": {"step": 0.5, "passes": 8, "shading": true, "termination": 0.9, "skipping": false,
                 "classification": "preintegrated", "background": [0.1, 0.2, 0.3], "light": {"direction": [1, 0, -1], "ambient": 0.2, "diffuse": 0.6, "specular": 0.4, "shininess": 16},
                 "mode": "path", "path": {"max_bounces": 7, "density_scale": 0.25, "sun": {"irradiance": [3, 2, 1], "angular_radius": 2},
                                          "sky": {"top": [0.5, 0.6, 0.7], "bottom": [0.01, 0.02, 0.03], "visible": true}}})");
  const Scene a = loadScene(dir.write("a.json", text));
  saveScene(a, (dir.path / "b.json").string());
  const Scene b = loadScene((dir.path / "b.json").string());
  CHECK(b.tree == TreeType::Join);
  CHECK(b.mesh == MeshConvention::Trilinear);
  CHECK(b.persistence == a.persistence);
  CHECK(b.relative);
  REQUIRE(b.groups.size() == 1);
  CHECK(b.groups[0].name == "pocket");
  CHECK(b.groups[0].segments == std::vector<uint32_t>{3, 4});
  CHECK(b.groups[0].transferFunction.color[1].srgb[2] == 1.0);
  CHECK(b.hidden == a.hidden);
  REQUIRE(b.camera);
  CHECK(b.camera->eye == a.camera->eye);
  CHECK(b.camera->fovDegrees == 25);
  CHECK(b.render.width == 320);
  CHECK(b.render.step == 0.5);
  CHECK(b.render.light.shininess == 16);
  CHECK(b.render.termination == 0.9);
  CHECK_FALSE(b.render.skipping);
  CHECK(b.render.classification == RenderSettings::Classification::Preintegrated);
  CHECK(b.render.background == a.render.background);
  CHECK(b.render.mode == RenderSettings::Mode::Path);
  CHECK(a.render.path.maxBounces == 7);
  CHECK(a.render.path.sun == std::array<double, 3>{3, 2, 1});
  CHECK(a.render.path.skyBottom[2] == 0.03);
  CHECK(a.render.path.skyVisible);
  CHECK(b.render.path == a.render.path);
  CHECK(b.groups[0].transferFunction.g == 0.6);
  CHECK(b.groups[0].transferFunction.emission == 2);
  CHECK(b.groups[0].transferFunction == a.groups[0].transferFunction);
  CHECK(b.defaultTransferFunction.colorMapName == "viridis");
  CHECK(b.defaultTransferFunction.color.size() == a.defaultTransferFunction.color.size());
  CHECK(b.volume.recipe->dims == a.volume.recipe->dims);
}

TEST_CASE("a sky map resolves against the scene's folder, is saved relative to it, and mistakes are named", "[scene]") {
  SceneDir dir;
  fs::create_directories(dir.path / "maps");
  dir.write("maps/Sky.EXR", "(the scene reads only where it is)");
  auto withSky = [](const std::string& sky) {
    return withTopLevel("render", R"({"mode": "path", "path": {"sky": )" + sky + "}}");
  };
  const std::string file = dir.write("a.json", withSky(R"({"map": "maps/Sky.EXR", "strength": 2.5, "rotation": -90})"));
  const Scene a = loadScene(file);
  CHECK(a.render.path.skyMap == (dir.path / "maps" / "Sky.EXR").string());
  CHECK(a.render.path.skyStrength == 2.5);
  CHECK(a.render.path.skyRotationDegrees == -90);
  fs::create_directories(dir.path / "saved");
  saveScene(a, (dir.path / "b.json").string());
  std::stringstream saved;
  saved << std::ifstream(dir.path / "b.json").rdbuf();
  CHECK(saved.str().find(R"("map": "maps/Sky.EXR")") != std::string::npos);
  CHECK(loadScene((dir.path / "b.json").string()).render.path == a.render.path);
  saveScene(a, (dir.path / "saved" / "c.json").string());  // elsewhere: absolute
  CHECK(loadScene((dir.path / "saved" / "c.json").string()).render.path == a.render.path);
  CHECK(loadScene(dir.write("plain.json", withSky("{}"))).render.path.skyMap.empty());

  auto error = [&](const std::string& sky) { return errorOf(dir.write("bad.json", withSky(sky))); };
  const std::string bad = (dir.path / "bad.json").string();
  CHECK(error(R"({"map": "maps/Sky.EXR", "top": [1, 1, 1]})") ==
        bad + ": render.path.sky.map is instead of render.path.sky.top and render.path.sky.bottom: give one or the other");
  CHECK(error(R"({"map": "sky.png"})") == bad + ": render.path.sky.map: sky.png: not an .exr file");
  CHECK(error(R"({"map": ""})") == bad + ": render.path.sky.map is empty");
  CHECK(error(R"({"map": 3})") == bad + ": render.path.sky.map must be a string");
  CHECK(error(R"({"map": "none.exr"})") ==
        bad + ": render.path.sky.map: " + (dir.path / "none.exr").string() + ": no such sky map");
  REQUIRE(::mkfifo((dir.path / "fifo.exr").c_str(), 0600) == 0);
  CHECK(error(R"({"map": "fifo.exr"})").find("fifo.exr: is not a regular file") != std::string::npos);
  CHECK(error(R"({"strength": -1})") == bad + ": render.path.sky.strength must be between 0 and 1e+06 (got -1)");
  CHECK(error(R"({"rotation": 400})") == bad + ": render.path.sky.rotation must be between -360 and 360 (got 400)");
}

TEST_CASE("every bundled scene loads", "[scene]") {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TOPOVOL_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    INFO(entry.path());
    const Scene s = loadScene(entry.path().string(), {std::string(TOPOVOL_SHARED_DIR) + "/data"});
    CHECK(validateTransferFunction(s.defaultTransferFunction).empty());
    ++count;
  }
  CHECK(count >= 1);
}

TEST_CASE("the default scene's groups are the phantom's cavity and shell", "[scene]") {
  const Scene s = loadScene(std::string(TOPOVOL_SOURCE_DIR) + "/scenes/default.json");
  const Volume v = loadSceneVolume(s);
  const Topology t = computeTopology(v, s.tree);
  const Segmentation seg = segmentAtThreshold(t.tree, t.pruning, absoluteThreshold(t, s.persistence), false);
  REQUIRE(seg.segments.size() == 3);
  const RegionStats &background = seg.segments[0].stats, &cavity = seg.segments[1].stats,
                    &shell = seg.segments[2].stats;
  CHECK(s.hidden == std::vector<uint32_t>{0});
  CHECK(background.bboxMin == std::array<int32_t, 3>{0, 0, 0});  // touches the volume's boundary
  for (int a = 0; a < 3; ++a) {
    CHECK(cavity.bboxMin[a] > shell.bboxMin[a]);  // inside the shell
    CHECK(cavity.bboxMax[a] < shell.bboxMax[a]);
  }
  CHECK(cavity.valueMin == background.valueMin);  // the Tooth problem: the same values
  CHECK(shell.valueMin > cavity.valueMin + 50);
  CHECK(s.groups[0].segments == std::vector<uint32_t>{1});
  CHECK(s.groups[1].segments == std::vector<uint32_t>{2});
}
