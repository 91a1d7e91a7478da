// topovol generate: writes a synthetic volume.
#include <iostream>

#include "src/commands.h"
#include "topology/input/input.h"

namespace topovol {

int runGenerate(const GenerateOptions& o, Progress& progress) {
  progress.begin("generating");
  const Volume v = generateVolume(o.recipe);
  progress.begin("writing the volume");
  writeRawVolume(v, o.output);
  const auto range = valueRange(v);
  std::cout << "wrote " << o.output << ": " << o.recipe.name << " " << v.dims[0] << "x" << v.dims[1] << "x" << v.dims[2]
            << " " << scalarTypeName(v.type) << ", values " << range[0] << ".." << range[1] << "\n";
  const auto named = parseOpenSciVisName(o.output);
  if (!named || named->dims != v.dims || named->type != v.type)
    std::cout << "note: the name does not state the layout; read it with --dims " << v.dims[0] << "," << v.dims[1]
              << "," << v.dims[2] << " --type " << scalarTypeName(v.type) << ", or name it "
              << openSciVisName("NAME", {v.dims, v.type}) << "\n";
  return kExitOk;
}

}  // namespace topovol
