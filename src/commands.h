// The subcommands of the topovol executable, as plain option structs and one function each.
// main.cpp parses the command line into these; each reports its stages to `progress` (main.cpp
// shows them on a terminal and cancels them on SIGINT or SIGTERM) and returns the exit status.
#pragma once

#include <optional>
#include <string>

#include "topology/base/base.h"
#include "topology/input/input.h"
#include "topology/topology.h"

namespace topovol {

// Exit statuses: 0 success, 2 bad usage or bad input, 1 an internal error.
enum ExitStatus { kExitOk = 0, kExitInternal = 1, kExitBadInput = 2 };  // 128 + N after signal N

struct AnalyzeOptions {
  std::string volumePath;
  VolumeFileOptions volumeFile;
  TreeType tree = TreeType::Contour;
  MeshConvention mesh = MeshConvention::Freudenthal;
  double persistence = 0;
  bool relative = false;
  std::string pairsCsv, curveCsv, treeJson, segmentsRaw, nodesCsv, arcsCsv;
  int histogramBins = 32;
};
int runAnalyze(const AnalyzeOptions& options, Progress& progress);

struct GenerateOptions {
  GenerateRecipe recipe;
  std::string output;
};
int runGenerate(const GenerateOptions& options, Progress& progress);

struct RenderOptions {
  std::string scenePath, output, dataDir;  // scenePath: a scene file, or a volume file alone
  VolumeFileOptions volumeFile;
  std::optional<int> passes, width, height;  // override the scene's
  std::optional<double> step;
};
int runRender(const RenderOptions& options, Progress& progress);

struct ExportCommandOptions {
  std::string scenePath, output, dataDir;  // scenePath: a scene file, or a volume file alone
  VolumeFileOptions volumeFile;
  bool perSegment = false;
};
int runExport(const ExportCommandOptions& options, Progress& progress);

}  // namespace topovol
