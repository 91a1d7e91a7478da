// The scene: the one description of what is shown, read by `topovol render`, the window and the
// export alike. Plain structs; the JSON format is documented beside its parser (scene_file.cpp)
// and in the README.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "render/scene/transfer_function.h"
#include "topology/input/input.h"
#include "topology/topology.h"

namespace topovol {

struct VolumeSource {
  std::string path;                              // resolved file, or empty with a recipe
  VolumeFileOptions file;                        // layout of an unnamed raw file, grid of a .vdb file
  std::optional<GenerateRecipe> recipe;          // a generated volume instead of a file
  std::optional<std::array<double, 3>> spacing;  // overrides the file's voxel size
};

// Which transfer function a segment takes: the scene's default, or that of scene.groups[index()].
// The one numbering of groups everywhere (code() is 0 for the default and g + 1 for groups[g], so
// that a zeroed array of them means "every segment takes the default").
class GroupId {
 public:
  constexpr GroupId() = default;  // the default transfer function
  static constexpr GroupId group(size_t index) { return GroupId(uint32_t(index + 1)); }
  constexpr bool isDefault() const { return code_ == 0; }
  constexpr size_t index() const { return code_ - 1; }  // of a group, not the default
  constexpr uint32_t code() const { return code_; }
  friend constexpr bool operator==(GroupId, GroupId) = default;

 private:
  explicit constexpr GroupId(uint32_t code) : code_(code) {}
  uint32_t code_ = 0;
};

struct SegmentGroup {
  std::string name;
  std::vector<uint32_t> segments;  // segment ids at the scene's threshold
  TransferFunction transferFunction;
  bool operator==(const SegmentGroup&) const = default;
};

// Camera positions are refused beyond this distance from the origin (world units), where rays'
// positions and sample numbers would no longer be exact.
inline constexpr double kMaxCameraCoordinate = 1e9;

struct Camera {
  std::array<double, 3> eye{0, 0, 0}, target{0, 0, 0}, up{0, 0, 1};  // world units
  double fovDegrees = 30;                                            // vertical
};

struct Light {
  std::array<double, 3> direction{-1, -1, -1};  // towards which the light travels
  double ambient = 0.3, diffuse = 0.7, specular = 0.2, shininess = 32;
};

// Light transport for render.mode "path" (render/path_tracer.h). Radiances and irradiances are
// linear RGB; the sun shines along render.light.direction.
struct PathSettings {
  int maxBounces = 4;        // scattering events a path continues past; 0: single scattering
  double densityScale = 1;   // extinction = densityScale * -ln(1 - opacity) per voxel
  std::array<double, 3> sun{2.5, 2.5, 2.5};  // irradiance on a plane facing it
  double sunRadiusDegrees = 0.27;            // angular radius (0: a point at infinity)
  // The sky: radiance along +z (top) to -z (bottom), linear between in the direction's z; or,
  // when skyMap names an EXR file (absolute), that equirectangular image (render/environment_map.h)
  // times skyStrength, turned by skyRotationDegrees about +z (as Blender's Mapping node turns it).
  std::array<double, 3> skyTop{0.45, 0.5, 0.55}, skyBottom{0.1, 0.1, 0.1};
  std::string skyMap;
  double skyStrength = 1, skyRotationDegrees = 0;
  bool skyVisible = false;   // rays from the eye that leave see the sky (else the background)
  bool operator==(const PathSettings&) const = default;
};

// A sky map's path (PathSettings::skyMap) made absolute, a relative one against `folder`: an .exr
// name of a regular file, which is not opened (a FIFO would block). Throws InputError ("PATH: not
// an .exr file", "no such sky map", "is a folder", ...).
std::string checkedSkyMap(const std::string& path, const std::string& folder);

struct RenderSettings {
  // march: emission-absorption marching with local shading (exact integral of the segment
  // tables); path: the path tracer (scattering, shadows, sun and sky).
  enum class Mode { March, Path } mode = Mode::March;
  PathSettings path;
  int width = 512, height = 512;
  double step = 1.0;  // world units along the ray (voxels at spacing 1)
  // Until completeScene: take the volume's finest spacing as the step (one sample a voxel along
  // its finest axis). A scene file's or the command line's step clears it.
  bool stepFromSpacing = true;
  int passes = 16;
  bool shading = false;
  double termination = 0.99;  // a ray stops once its opacity reaches this
  bool skipping = true;       // march only inside bricks (false: everywhere; the same image, slower)
  // Which segment a sample takes: voxel (the nearest voxel's, as the original TopoVol) or exact
  // (by its value and its component within its voxel cell: render/segment_rule.h).
  enum class Boundary { Voxel, Exact } boundary = Boundary::Exact;
  // How a step between two samples is classified: point (the transfer function at the sample, for
  // the whole step) or pre-integrated (over the values the step runs through: TransferTable::integrate).
  enum class Classification { Point, Preintegrated } classification = Classification::Point;
  Light light;
  std::array<double, 3> background{0, 0, 0};  // sRGB
};

struct Scene {
  std::string file;  // the scene file, for messages
  VolumeSource volume;
  TreeType tree = TreeType::Contour;
  MeshConvention mesh = MeshConvention::Freudenthal;  // whose topology: TTK's triangulation or the interpolant's
  double persistence = 0;
  bool relative = false;                     // persistence is a fraction of the value range
  bool suggestedPersistence = false;         // none was given: prepareScene takes suggestedThreshold's
  TransferFunction defaultTransferFunction;  // for segments in no group
  std::vector<SegmentGroup> groups;
  std::vector<uint32_t> hidden;
  std::optional<Camera> camera;  // absent: framed on the volume
  RenderSettings render;
};

// What exact boundaries assume of the tree's mesh, for the window and the README: nothing for the
// trilinear mesh, whose tree is that of the field the renderer samples; for Freudenthal's, where
// they can be off.
inline const char* exactBoundaryCaveat(MeshConvention mesh) {
  return mesh == MeshConvention::Trilinear
             ? ""
             : "exact boundaries follow the trilinear field the renderer samples; the Freudenthal tree is of "
               "another interpolant, so where the two differ (a voxel face or cell whose corners connect "
               "differently under them) a boundary can be off by up to a voxel: choose the trilinear mesh "
               "for exact boundaries everywhere";
}

// Folders to look in for a scene's relative paths after the scene's own folder: `option` (the
// --data argument, may be empty), then the folders of $TOPOVOL_DATA (separated by ':').
std::vector<std::string> dataSearchPath(const std::string& option);

// Reads a scene file. Relative volume paths are resolved against the scene's folder, then
// `dataDirs`. Throws InputError naming the file and the key for malformed JSON, an unknown key, a
// wrong type or an out-of-range value, and a volume file found nowhere (saying where it looked).
Scene loadScene(const std::string& path, const std::vector<std::string>& dataDirs = {});

// A scene from JSON text (a script's or the Python module's), as loadScene reads a file; `name`
// stands for the file in messages, and relative paths are resolved against the working folder,
// then `dataDirs`.
Scene parseScene(const std::string& text, const std::string& name, const std::vector<std::string>& dataDirs = {});

// A scene for a volume file alone (`topovol view VOLUME`, `topovol render VOLUME`): its contour
// tree at the suggested threshold, everything shown, and no transfer function or camera yet
// (completeScene fills them in); `path` may be a folder holding a DICOM series. Throws InputError
// if there is no such file or folder.
Scene volumeScene(const std::string& path, const VolumeFileOptions& file = {});

// A scene file (.json) as loadScene reads it, or a volume file alone as volumeScene makes it (with
// `file` for an unnamed raw file or a grid; refused for a scene file).
Scene loadSceneOrVolume(const std::string& path, const std::vector<std::string>& dataDirs,
                        const VolumeFileOptions& file = {});

// Writes a scene that loadScene reads back to the same Scene (atomically), given the same
// `dataDirs`: the volume's path relative to the scene's folder or a data folder when under one.
void saveScene(const Scene& scene, const std::string& path, const std::vector<std::string>& dataDirs = {});

// JSON text with each shown segment's group name and transfer function (`groups` and `shown` as
// segmentGroups and shownSegments give them), for the metadata of exported files:
// {"segments": [{"id": 1, "group": "cavity", "transfer_function": {...}}, ...]}.
std::string segmentTransferFunctionsJson(const Scene& scene, const std::vector<GroupId>& groups,
                                         const std::vector<char>& shown);

// JSON text with how the scene is viewed and lit, for the metadata of exported files (the keys as
// in a scene file): {"image": {"width": W, "height": H}, "background": [r, g, b] (sRGB), "camera":
// {"eye", "target", "up", "fov" (vertical, degrees)} (none if the scene has none yet), "mode",
// "light": {"direction"}, "path": {render.path's keys, and the default transfer function's "g"
// and "emission"}}.
std::string viewJson(const Scene& scene);

// The scene's volume: read from its file or generated.
Volume loadSceneVolume(const Scene& scene);

}  // namespace topovol
