// The render section of a scene file (keys and defaults: scene_file.cpp's opening comment).
#include <array>
#include <filesystem>
#include <string>

#include "render/scene/object_reader.h"

namespace topovol::scene_file {

namespace {

// Linear radiances and irradiances: finite, >= 0, and far from float's limits.
std::array<double, 3> radiance(ObjectReader& r, const std::string& key, const std::array<double, 3>& fallback) {
  const std::array<double, 3> v = r.vec3(key, fallback);
  for (double c : v)
    if (!(c >= 0 && c <= 1e6)) r.fail(r.keyPath(key) + " components must be between 0 and 1e6");
  return v;
}

// The sky map at `key`, relative to the scene's folder unless absolute (checkedSkyMap).
std::string skyMapPath(ObjectReader& r, const std::string& key) {
  const std::string given = r.text(key, "");
  if (given.empty()) r.fail(r.keyPath(key) + " is empty");
  try {
    return checkedSkyMap(given, std::filesystem::path(r.file()).parent_path().string());
  } catch (const InputError& e) {
    r.fail(r.keyPath(key) + ": " + e.what());
  }
}

void readPath(ObjectReader p, PathSettings& path) {
  path.maxBounces = p.integer("max_bounces", path.maxBounces, 0, 1024);
  path.densityScale = p.number("density_scale", path.densityScale, 1e-6, 1e6);
  if (p.has("sun")) {
    ObjectReader sun = p.object("sun");
    path.sun = radiance(sun, "irradiance", path.sun);
    path.sunRadiusDegrees = sun.number("angular_radius", path.sunRadiusDegrees, 0, 45);
    sun.finish();
  }
  if (p.has("sky")) {
    ObjectReader sky = p.object("sky");
    if (sky.has("map") && (sky.has("top") || sky.has("bottom")))
      sky.fail(sky.keyPath("map") + " is instead of " + sky.keyPath("top") + " and " + sky.keyPath("bottom") +
               ": give one or the other");
    path.skyMap = sky.has("map") ? skyMapPath(sky, "map") : "";
    path.skyTop = radiance(sky, "top", path.skyTop);
    path.skyBottom = radiance(sky, "bottom", path.skyBottom);
    path.skyStrength = sky.number("strength", path.skyStrength, 0, 1e6);
    path.skyRotationDegrees = sky.number("rotation", path.skyRotationDegrees, -360, 360);
    path.skyVisible = sky.boolean("visible", path.skyVisible);
    sky.finish();
  }
  p.finish();
}

template <class E>
E choice(ObjectReader& r, const std::string& key, const std::array<const char*, 2>& names, E fallback) {
  const std::string name = r.text(key, names[int(fallback)]);
  for (int i = 0; i < 2; ++i)
    if (name == names[i]) return E(i);
  r.fail(r.keyPath(key) + ": '" + shortText(name) + "' is neither " + names[0] + " nor " + names[1]);
}

constexpr std::array<const char*, 2> kModes{"march", "path"}, kBoundaries{"voxel", "exact"},
    kClassifications{"point", "preintegrated"};

json skyJson(const PathSettings& p) {
  json sky = {{"strength", p.skyStrength}, {"rotation", p.skyRotationDegrees}, {"visible", p.skyVisible}};
  if (p.skyMap.empty()) sky["top"] = p.skyTop, sky["bottom"] = p.skyBottom;
  else sky["map"] = p.skyMap;
  return sky;
}

}  // namespace

void readRender(ObjectReader o, RenderSettings& s) {
  s.mode = choice(o, "mode", kModes, s.mode);
  if (o.has("path")) readPath(o.object("path"), s.path);
  if (o.has("step")) {
    s.step = o.number("step", s.step, 1e-6, 1e6);
    s.stepFromSpacing = false;
  }
  s.passes = o.integer("passes", s.passes, 1, 1 << 16);
  s.shading = o.boolean("shading", s.shading);
  s.termination = o.number("termination", s.termination, 1e-3, 1);
  s.skipping = o.boolean("skipping", s.skipping);
  s.boundary = choice(o, "boundary", kBoundaries, s.boundary);
  s.classification = choice(o, "classification", kClassifications, s.classification);
  s.background = o.vec3("background", s.background);
  for (double c : s.background)
    if (!(c >= 0 && c <= 1)) o.fail(o.keyPath("background") + " components must be in [0, 1]");
  if (o.has("light")) {
    ObjectReader l = o.object("light");
    Light& light = s.light;
    light.direction = l.vec3("direction", light.direction);
    if (light.direction == std::array<double, 3>{0, 0, 0}) l.fail(l.keyPath("direction") + " must not be zero");
    light.ambient = l.number("ambient", light.ambient, 0, 1);
    light.diffuse = l.number("diffuse", light.diffuse, 0, 1);
    light.specular = l.number("specular", light.specular, 0, 1);
    light.shininess = l.number("shininess", light.shininess, 1, 1e4);
    l.finish();
  }
  o.finish();
}

json renderJson(const RenderSettings& s) {
  const Light& l = s.light;
  const PathSettings& p = s.path;
  return {{"mode", kModes[int(s.mode)]},
          {"step", s.step},
          {"passes", s.passes},
          {"shading", s.shading},
          {"termination", s.termination},
          {"skipping", s.skipping},
          {"boundary", kBoundaries[int(s.boundary)]},
          {"classification", kClassifications[int(s.classification)]},
          {"background", s.background},
          {"light",
           {{"direction", l.direction},
            {"ambient", l.ambient},
            {"diffuse", l.diffuse},
            {"specular", l.specular},
            {"shininess", l.shininess}}},
          {"path",
           {{"max_bounces", p.maxBounces},
            {"density_scale", p.densityScale},
            {"sun", {{"irradiance", p.sun}, {"angular_radius", p.sunRadiusDegrees}}},
            {"sky", skyJson(p)}}}};
}

}  // namespace topovol::scene_file
