// Environment maps: looked up as Blender's Environment Texture looks them up (the directions'
// colours below were rendered by Blender 3.4's Cycles from the same 8x4 map), turned about +z,
// read from EXR files with every bad file refused by name; and in the path tracer the white furnace
// under a map, and a map of the gradient sky drawing what the gradient draws.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <OpenImageIO/imageio.h>

#include "render/environment_map.h"
#include "render/path_sampling.h"
#include "tests/support/render_scenes.h"
#include "tests/support/temp_folder.h"

using namespace topovol;
using namespace topovol::test;
namespace fs = std::filesystem;

namespace {

// Columns in pairs red, green, blue, white; the top two rows at 1, the bottom two at 0.5.
EnvironmentMap probeMap() {
  EnvironmentMap map{Image(8, 4)};
  const std::array<std::array<float, 3>, 4> colours{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}}};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x)
      for (int c = 0; c < 3; ++c) map.image.pixel(x, y)[c] = colours[size_t(x / 2)][size_t(c)] * (y < 2 ? 1.0f : 0.5f);
  return map;
}

void checkNear(const std::array<float, 3>& got, const std::array<float, 3>& want, float tolerance = 1e-5f) {
  INFO("got " << got[0] << " " << got[1] << " " << got[2] << ", want " << want[0] << " " << want[1] << " " << want[2]);
  for (int c = 0; c < 3; ++c) CHECK(std::abs(got[size_t(c)] - want[size_t(c)]) <= tolerance);
}

// An EXR file of `channels` float channels, `value(x, y, c)` each.
template <class F> void writeExr(const std::string& path, int width, int height, int channels, F&& value) {
  std::vector<float> pixels;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < channels; ++c) pixels.push_back(value(x, y, c));
  auto out = OIIO::ImageOutput::create(path);
  REQUIRE(out);
  REQUIRE(out->open(path, OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::FLOAT)));
  REQUIRE(out->write_image(OIIO::TypeDesc::FLOAT, pixels.data()));
  REQUIRE(out->close());
}

std::string readError(const std::string& path) {
  try {
    EnvironmentMap::read(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Vec3 unit(double x, double y, double z) { return normalized(Vec3{x, y, z}); }

}  // namespace

TEST_CASE("an environment map is looked up as Blender's Environment Texture looks it up", "[render][path]") {
  const EnvironmentMap map = probeMap();
  // Blender: +x sees the middle of the image, +y a quarter in, -y three quarters, -x its edge;
  // the horizon lies between the second and third rows, +z at the top.
  checkNear(map(unit(1, 0, 0)), {0, 0.375f, 0.375f});
  checkNear(map(unit(-1, 0, 0)), {0.75f, 0.375f, 0.375f});
  checkNear(map(unit(0, 1, 0)), {0.375f, 0.375f, 0});
  checkNear(map(unit(0, -1, 0)), {0.375f, 0.375f, 0.75f});
  checkNear(map(unit(1, 0, 0.5)), {0, 0.5f, 0.5f});
  checkNear(map(unit(1, 0, -0.5)), {0, 0.25f, 0.25f});
  // The poles take the first and last rows.
  checkNear(map(unit(0, 0, 1)), {0, 0.5f, 0.5f});
  checkNear(map(unit(0, 0, -1)), {0, 0.25f, 0.25f});
  // Between pixel centres the lookup is bilinear: a quarter pixel into the red pair from the edge.
  const double u = 0.25 / 8;  // (u = 0.5 - atan2(y, x) / 2pi)
  const double phi = 2 * path::kPi * (0.5 - u);
  checkNear(map(unit(std::cos(phi), std::sin(phi), 0)), {0.75f, 0.1875f, 0.1875f});
}

TEST_CASE("the sky turns its map about +z and scales it by its strength", "[render][path]") {
  const EnvironmentMap map = probeMap();
  const double turn = path::kPi / 2;
  const path::Sky sky{{0, 0, 0}, {0, 0, 0}, &map, 2, std::cos(turn), std::sin(turn)};
  const std::array<float, 3> plusY = map(unit(0, 1, 0));
  checkNear(sky(unit(1, 0, 0)), {2 * plusY[0], 2 * plusY[1], 2 * plusY[2]});
  CHECK_FALSE(sky.dark());
  CHECK(path::Sky{{0, 0, 0}, {0, 0, 0}, &map, 0, 1, 0}.dark());
  CHECK(path::Sky{{0, 0, 0}, {0, 0, 0}, nullptr, 1, 1, 0}.dark());
}

TEST_CASE("environment maps are read from EXR files, and bad ones refused by name", "[render][path]") {
  const TempFolder dir("envmap");
  writeExr(dir.file("rgba.exr"), 6, 3, 4, [](int x, int y, int c) { return float(x + 10 * y + 100 * c); });
  const EnvironmentMap rgba = EnvironmentMap::read(dir.file("rgba.exr"));
  REQUIRE(rgba.image.width == 6);
  REQUIRE(rgba.image.height == 3);
  CHECK(rgba.image.pixel(4, 2)[0] == 24);
  CHECK(rgba.image.pixel(4, 2)[2] == 224);
  writeExr(dir.file("grey.exr"), 2, 1, 1, [](int x, int, int) { return float(x + 1); });
  const EnvironmentMap grey = EnvironmentMap::read(dir.file("grey.exr"));
  CHECK(std::vector<float>(grey.image.rgb) == std::vector<float>{1, 1, 1, 2, 2, 2});

  writeExr(dir.file("nan.exr"), 4, 2, 3, [](int x, int y, int) { return x == 3 && y == 1 ? NAN : 1.0f; });
  CHECK(readError(dir.file("nan.exr")) == dir.file("nan.exr") + ": pixel (3, 1) has radiance nan; an environment map's must be finite and >= 0");
  writeExr(dir.file("negative.exr"), 4, 2, 3, [](int x, int, int c) { return x == 1 && c == 2 ? -0.5f : 1.0f; });
  CHECK(readError(dir.file("negative.exr")).find("pixel (1, 0) has radiance -0.5") != std::string::npos);
  CHECK(readError(dir.file("missing.exr")) == dir.file("missing.exr") + ": no such EXR file");
  fs::create_directories(dir.file("folder.exr"));
  CHECK(readError(dir.file("folder.exr")) == dir.file("folder.exr") + ": is a folder, not an EXR file");
  REQUIRE(::mkfifo(dir.file("fifo.exr").c_str(), 0600) == 0);
  CHECK(readError(dir.file("fifo.exr")) == dir.file("fifo.exr") + ": is not a regular file (a FIFO or a device?), not an EXR file");
  std::ofstream(dir.file("text.exr")) << "not an image";
  CHECK(readError(dir.file("text.exr")).rfind(dir.file("text.exr") + ": cannot read the EXR file", 0) == 0);
  // Cut in half: OpenEXR finds the pixels missing.
  const auto size = fs::file_size(dir.file("rgba.exr"));
  fs::copy_file(dir.file("rgba.exr"), dir.file("cut.exr"));
  fs::resize_file(dir.file("cut.exr"), size / 2);
  CHECK(readError(dir.file("cut.exr")).rfind(dir.file("cut.exr") + ": cannot read the EXR file", 0) == 0);
}

TEST_CASE("the white furnace under an environment map: albedo 1 gives the map's radiance everywhere", "[render][path]") {
  const TempFolder dir("envmap");
  writeExr(dir.file("grey.exr"), 16, 8, 3, [](int, int, int) { return 0.5f; });
  const Volume v = twoBumps();
  Scene s = segmentedScene(v);
  s.render.mode = RenderSettings::Mode::Path;
  s.defaultTransferFunction.color = {{0, {1, 1, 1}}, {255, {1, 1, 1}}};
  s.render.path.sun = {0, 0, 0};
  s.render.path.skyMap = dir.file("grey.exr");
  s.render.path.skyStrength = 3;
  s.render.path.skyRotationDegrees = 30;
  s.render.path.skyVisible = true;
  s.render.path.maxBounces = 1024;
  const Image image = render(v, s, 2);
  float worst = 0;
  for (float c : image.rgb) worst = std::max(worst, std::abs(c - 1.5f));
  INFO("largest difference from 1.5: " << worst);
  CHECK(worst < 3e-4f);
}

TEST_CASE("a map of the gradient sky draws what the gradient sky draws", "[render][path]") {
  const TempFolder dir("envmap");
  const std::array<float, 3> top{0.9f, 0.6f, 0.3f}, bottom{0.05f, 0.1f, 0.2f};
  constexpr int kHeight = 512;
  // Each row at its centre's height: v = (y + 0.5) / height, z = cos(pi v).
  writeExr(dir.file("gradient.exr"), 8, kHeight, 3, [&](int, int y, int c) {
    const double z = std::cos(path::kPi * (y + 0.5) / kHeight), w = 0.5 * (z + 1);
    return float(bottom[size_t(c)] * (1 - w) + top[size_t(c)] * w);
  });
  const Volume v = twoBumps();
  Scene gradient = segmentedScene(v);
  gradient.render.mode = RenderSettings::Mode::Path;
  gradient.render.path.sun = {0, 0, 0};
  gradient.render.path.skyTop = {top[0], top[1], top[2]};
  gradient.render.path.skyBottom = {bottom[0], bottom[1], bottom[2]};
  gradient.render.path.skyVisible = true;
  Scene mapped = gradient;
  mapped.render.path.skyMap = dir.file("gradient.exr");
  mapped.render.path.skyRotationDegrees = 123;  // (the gradient does not turn)
  // The same random numbers: the images differ only by the map's interpolation between rows.
  const Image a = render(v, gradient, 4), b = render(v, mapped, 4);
  CHECK(litPixels(a) > 100);
  double worst = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) worst = std::max(worst, double(std::abs(a.rgb[i] - b.rgb[i])));
  INFO("largest difference: " << worst);
  CHECK(worst < 2e-3);
}
