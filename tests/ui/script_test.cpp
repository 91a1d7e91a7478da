// The window's script: every verb of the reference is read, mistakes name the file and line, and a
// script runs on a session without a window as far as it needs no window.
#include "ui/script.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "render/scene/scene.h"
#include "tests/support/temp_folder.h"
#include "ui/session.h"

using namespace topovol;
using topovol::test::TempFolder;

namespace {

const std::string kDefaultScene = std::string(TOPOVOL_SOURCE_DIR) + "/scenes/default.json";

std::string readError(const TempFolder& dir, const std::string& text) {
  try {
    readScript(dir.write("steps.txt", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Runs a script on a session as the window's loop does, without panels; returns its error, or "".
std::string runWithoutWindow(const std::string& path, Session& s) {
  ScriptRunner script(path);
  const auto until = Session::Clock::now() + std::chrono::minutes(2);
  try {
    while (script.running() && Session::Clock::now() < until) {
      s.poll();
      s.takeFrame();
      script.run(s, nullptr);
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  } catch (const InputError& e) {
    return e.what();
  }
  REQUIRE(script.quit());
  return "";
}

}  // namespace

TEST_CASE("every verb the reference lists is read, with the arguments it shows", "[ui]") {
  TempFolder dir("script_read");
  std::istringstream reference(scriptReference());
  std::string line;
  int verbs = 0;
  while (std::getline(reference, line)) {
    const std::string head = line.substr(2, line.find("  ", 2) - 2);  // "  VERB ARGUMENTS  what it does"
    const std::string verb = head.substr(0, head.find(' '));
    const std::string arguments = head.size() > verb.size() ? head.substr(verb.size() + 1) : "";
    // An example argument for the shapes the reference shows.
    std::string example;
    if (arguments == "ID" || arguments == "N")
      example = "1";
    else if (arguments == "FRACTION" || arguments == "DEGREES" || arguments == "TOP" || arguments == "FACTOR" ||
             arguments == "NOTCHES")
      example = "0.5";
    else if (arguments == "VALUE ALPHA" || arguments == "DX DY" || arguments == "X Y")
      example = "1 0.5";
    else if (arguments == "V0 A0 V1 A1")
      example = "1 0.5 2 0.25";
    else if (arguments.find('|') != std::string::npos)
      example = arguments.substr(0, arguments.find('|'));
    else if (verb == "colormap")
      example = "viridis";
    else if (!arguments.empty())
      example = "some name";
    INFO(line);
    const std::vector<ScriptStep> steps = readScript(dir.write("one.txt", verb + " " + example + "\n"));
    CHECK(steps.size() == (verb == "quit" ? 1u : 2u));  // a quit is added after the last step
    ++verbs;
  }
  CHECK(verbs == 38);
}

TEST_CASE("script mistakes name the file, the line and what is wrong", "[ui]") {
  TempFolder dir("script_errors");
  CHECK_THAT(readError(dir, "# a comment\n\nfrobnicate 3\n"),
             Catch::Contains("steps.txt:3") && Catch::Contains("unknown step 'frobnicate'"));
  CHECK_THAT(readError(dir, "orbit\n"), Catch::Contains("steps.txt:1") && Catch::Contains("orbit needs a number"));
  CHECK_THAT(readError(dir, "orbit 1e308\n"), Catch::Contains("orbit needs degrees"));
  CHECK_THAT(readError(dir, "orbit nan\n"), Catch::Contains("orbit needs a number"));
  CHECK_THAT(readError(dir, "tf-drag 1 2 3\n"), Catch::Contains("tf-drag needs 4 numbers"));
  CHECK_THAT(readError(dir, "opacity 1 2 3\n"), Catch::Contains("opacity needs 2 numbers"));
  CHECK_THAT(readError(dir, "hide 2.5\n"), Catch::Contains("hide needs a segment id"));
  CHECK_THAT(readError(dir, "hide -1\n"), Catch::Contains("hide needs a segment id"));
  CHECK_THAT(readError(dir, "threshold 1.5\n"), Catch::Contains("threshold needs a fraction"));
  CHECK_THAT(readError(dir, "wait-passes 0\n"), Catch::Contains("wait-passes needs a whole number from 1 to 65536"));
  CHECK_THAT(readError(dir, "wait-passes 65537\n"), Catch::Contains("wait-passes needs a whole number"));
  CHECK_THAT(readError(dir, "tree merge\n"), Catch::Contains("tree needs one of join|split|contour"));
  CHECK_THAT(readError(dir, "boundary smooth\n"), Catch::Contains("boundary needs one of voxel|exact"));
  CHECK_THAT(readError(dir, "colormap jet\n"), Catch::Contains("unknown colour map 'jet'"));
  CHECK_THAT(readError(dir, "open\n"), Catch::Contains("open needs PATH"));
  CHECK_THAT(readError(dir, "quit now\n"), Catch::Contains("quit takes nothing"));
  CHECK(readError(dir, "").empty());
  CHECK(readScript(dir.write("empty.txt", "")).size() == 1);  // the quit added
  CHECK_THROWS_WITH(readScript(dir.path.string()), Catch::Contains("is a folder"));
}

TEST_CASE("a script edits the session as the window would, and saves it", "[ui]") {
  TempFolder dir("script_run");
  Session s({});
  s.imageSize = {40, 32};
  const std::string saved = dir.file("saved.json");
  const std::string script = dir.write("steps.txt", "open " + kDefaultScene +
                                                        "\n"
                                                        "function bone\nassign 0\ncolormap cool-warm\n"
                                                        "opacity 200 0.5\nhide 2\nboundary voxel\nclassification preintegrated\nmode path\norbit 90\n"
                                                        "wait-passes 1\nsave-scene " +
                                                        saved + "\n");
  REQUIRE(runWithoutWindow(script, s).empty());
  CHECK(s.frame().passes == 1);
  const Scene back = loadScene(saved);
  REQUIRE(back.groups.size() == 3);  // the default scene's two, and bone
  CHECK(back.groups[2].name == "bone");
  CHECK(back.groups[2].segments == std::vector<uint32_t>{0});
  CHECK(back.groups[2].transferFunction.colorMapName == "cool-warm");
  CHECK(std::find(back.hidden.begin(), back.hidden.end(), 2u) != back.hidden.end());
  CHECK(back.render.boundary == RenderSettings::Boundary::Voxel);
  CHECK(back.render.classification == RenderSettings::Classification::Preintegrated);
  CHECK(back.render.mode == RenderSettings::Mode::Path);
  CHECK(back.camera->eye != loadScene(kDefaultScene).camera->eye);
  // The script's wait-passes and the window's size are not the scene's.
  CHECK(back.render.passes == 16);
  CHECK(back.render.width == 512);
  CHECK(back.render.height == 512);
}

TEST_CASE("a saved scene names its volume relative to its folder or the data folder", "[ui]") {
  TempFolder dir("script_paths");
  const std::string data = std::string(TOPOVOL_SHARED_DIR) + "/data";
  Session s({data});
  s.imageSize = {40, 32};
  const std::string inData = dir.file("in_data.json"), beside = dir.file("beside.json");
  const std::string volume = dir.file("v_8x8x8_uint8.raw");
  {
    std::ofstream out(volume, std::ios::binary);
    for (int i = 0; i < 512; ++i) out.put(char(i % 7 * 30));
  }
  const std::string nucleon = std::string(TOPOVOL_SOURCE_DIR) + "/scenes/nucleon.json";
  REQUIRE(runWithoutWindow(dir.write("a.txt", "open " + nucleon + "\nsave-scene " + inData + "\n"), s).empty());
  REQUIRE(runWithoutWindow(dir.write("b.txt", "open " + volume + "\nsave-scene " + beside + "\n"), s).empty());
  std::ifstream a(inData), b(beside);
  const std::string first((std::istreambuf_iterator<char>(a)), {}), second((std::istreambuf_iterator<char>(b)), {});
  CHECK_THAT(first, Catch::Contains("\"path\": \"nucleon_41x41x41_uint8.raw\""));
  CHECK_THAT(second, Catch::Contains("\"path\": \"v_8x8x8_uint8.raw\""));
  CHECK(std::filesystem::equivalent(loadScene(inData, {data}).volume.path, data + "/nucleon_41x41x41_uint8.raw"));
}

TEST_CASE("a step that cannot run names the line, and mouse steps need the window", "[ui]") {
  TempFolder dir("script_fail");
  Session s({});
  CHECK_THAT(runWithoutWindow(dir.write("a.txt", "hide 1\n"), s), Catch::Contains("a.txt:1: hide: no scene is open"));
  const std::string open = "open " + kDefaultScene + "\n";
  CHECK_THAT(runWithoutWindow(dir.write("b.txt", open + "hide 99\n"), s),
             Catch::Contains("b.txt:2: hide: segment 99 does not exist"));
  CHECK_THAT(runWithoutWindow(dir.write("c.txt", open + "tf-click 100 0.5\n"), s),
             Catch::Contains("c.txt:2: tf-click: tf-click needs the window"));
  CHECK_THAT(runWithoutWindow(dir.write("d.txt", "screenshot x.png\n"), s), Catch::Contains("needs the window"));
}
