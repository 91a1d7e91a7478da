// topovol export: the scene's classification as an OpenVDB file for Blender.
#include <filesystem>
#include <iostream>

#include "render/output/output.h"
#include "src/commands.h"
#include "src/resources.h"
#include "topology/base/base.h"

namespace topovol {

int runExport(const ExportCommandOptions& o, Progress& progress) {
  checkOutputPath(o.output);
  if (std::filesystem::path(o.output).extension() != ".vdb")
    throw InputError(o.output + ": the export is an OpenVDB file: name it .vdb");
  Scene scene = loadSceneOrVolume(o.scenePath, dataSearchPath(o.dataDir), o.volumeFile);
  checkOutputsApart({o.output}, {o.scenePath, scene.volume.path, scene.render.path.skyMap});
  checkSkyMap(scene);
  const SceneData data = prepareScene(scene, progress, Resegment::No);
  completeScene(scene, data);
  progress.begin("building and writing the grids");
  ExportOptions options;
  options.perSegment = o.perSegment;
  const std::vector<ExportedGrid> grids = exportVdb(scene, data, o.output, options);
  progress.pause();
  std::cout << "scene     " << o.scenePath << ": " << data.segmentation.segments.size() << " segments, "
            << scene.hidden.size() << " hidden\n";
  for (const ExportedGrid& g : grids)
    std::cout << "grid      " << g.name << ": " << g.activeVoxels << " active voxels\n";
  if (!grids.empty() && grids.front().activeVoxels == 0)
    std::cerr << "topovol: note: " << o.scenePath << " shows no voxel (every segment hidden): the grids are empty\n";
  std::cout << "wrote     " << o.output << "\n";
  if (const std::string script = blenderScript(); !script.empty())
    std::cout << "blender   blender -b --factory-startup --python " << script << " -- " << o.output << " IMAGE.png\n";
  return kExitOk;
}

}  // namespace topovol
