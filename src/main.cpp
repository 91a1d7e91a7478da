// The topovol command line: parses arguments into each command's options, shows progress, stops
// cleanly on SIGINT/SIGTERM, and maps errors to exit statuses (0 ok, 2 bad usage or input,
// 1 internal error, 128 + N after signal N). CLI11 is compiled here only.
#include <csignal>
#include <filesystem>
#include <iostream>
#include <limits>

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include "src/commands.h"
#include "src/resources.h"
#include "src/status_line.h"
#include "ui/viewer.h"

namespace topovol {
namespace {

// A whole number from 1 to 2^31-1 (a dimension), read from the text: CLI11 would saturate a larger
// one to INT64_MAX and the message would show that instead.
CLI::Validator dimension() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 10 && text.find_first_not_of("0123456789") == text.npos;
        if (!digits || std::stoll(text) < 1 || std::stoll(text) > kMaxVoxels)
          return "must be a whole number from 1 to 2147483647 (got " + shortText(text) + ")";
        return {};
      },
      "1..2^31-1");
}

// --dims X,Y,Z --type T for raw files named otherwise.
void addVolumeOptions(CLI::App& cmd, std::vector<int64_t>& dims, std::string& type, std::string& grid) {
  cmd.add_option("--dims", dims, "X,Y,Z of a raw file whose name does not state them")
      ->delimiter(',')
      ->expected(3)
      ->check(dimension());
  cmd.add_option("--type", type, "value type of such a raw file: uint8 int8 uint16 int16 uint32 int32 float32 float64");
  cmd.add_option("--grid", grid, "grid of a .vdb file to read (default: the first float grid)");
}

std::optional<RawLayout> layoutFrom(const std::vector<int64_t>& dims, const std::string& type) {
  if (dims.empty() && type.empty()) return std::nullopt;
  if (dims.size() != 3 || type.empty()) throw InputError("--dims X,Y,Z and --type T go together");
  RawLayout layout;
  layout.dims = {dims[0], dims[1], dims[2]};
  if (!parseScalarType(type, layout.type)) throw InputError("--type: unknown value type '" + type + "'");
  return layout;
}

TreeType treeFrom(const std::string& name) {
  TreeType t;
  if (!parseTreeType(name, t)) throw InputError("--tree: unknown tree '" + name + "' (join, split or contour)");
  return t;
}

// The first SIGINT or SIGTERM asks the work to stop at its next check (temporary files are
// removed as the stack unwinds, existing outputs stay); a second one ends the process at once.
void onSignal(int signal) {
  if (interruptSignal() != 0) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
    return;
  }
  interrupt(signal);
}

void installSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
}

// A range check that, unlike CLI::Range, refuses NaN.
CLI::Validator finiteIn(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x) || !(x >= lo && x <= hi))
          return "must be a number from " + CLI::detail::to_string(lo) + " to " + CLI::detail::to_string(hi);
        return {};
      },
      "NUMBER in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

// A whole number >= 0, with a short message (CLI::NonNegativeNumber prints double's largest value).
CLI::Validator nonNegativeWhole() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        int64_t x = 0;
        if (!CLI::detail::lexical_cast(text, x) || x < 0) return "must be a whole number >= 0";
        return {};
      },
      "INTEGER >= 0");
}

// A file name: not empty (an empty value would read as "not given").
CLI::Validator fileName() {
  return CLI::Validator([](std::string& text) -> std::string { return text.empty() ? "needs a file name" : ""; },
                        "FILE");
}

// A scene argument and where to look for its volume (render, export).
// A scene, or a volume file alone (taking the window's defaults), with what an unnamed raw file needs.
struct SceneArguments {
  std::vector<int64_t> dims;
  std::string type, grid;
  void add(CLI::App& cmd, std::string& scenePath, std::string& dataDir, bool required) {
    auto* path = cmd.add_option("scene", scenePath,
                                "scene file (see README, \"Scene files\"), a bundled scene's name, or a volume file");
    if (required) path->required();
    cmd.add_option("--data", dataDir, "folder to look for the scene's volume in (also $TOPOVOL_DATA)");
    addVolumeOptions(cmd, dims, type, grid);
  }
  VolumeFileOptions volumeFile() const {
    VolumeFileOptions file;
    file.layout = layoutFrom(dims, type);
    file.gridName = grid;
    return file;
  }
};

// The options every command takes.
struct CommonOptions {
  int threads = 0;
  bool quiet = false;
  void add(CLI::App& cmd, const std::string& threadsHelp) {
    cmd.add_option("--threads", threads, threadsHelp)->check(nonNegativeWhole());
    cmd.add_flag("-q,--quiet", quiet, "no progress line on the terminal");
  }
};

// Each command: its options as CLI11 fills them, and how it runs once parsed.
struct AnalyzeCommand {
  AnalyzeOptions options;
  std::vector<int64_t> dims;
  std::string type, grid, tree = "contour", mesh = "freudenthal";
  CLI::App* cmd = nullptr;

  void add(CLI::App& app, CommonOptions& common) {
    cmd = app.add_subcommand("analyze", "compute the tree, persistence pairs and the simplified segmentation");
    cmd->add_option("volume", options.volumePath, "volume file (.raw named <name>_<X>x<Y>x<Z>_<type>.raw, or .vdb)")
        ->required();
    addVolumeOptions(*cmd, dims, type, grid);
    cmd->add_option("--tree", tree, "join, split or contour")->capture_default_str();
    cmd->add_option("--mesh", mesh, "freudenthal (TTK's triangulation) or trilinear (the rendered interpolant)")
        ->capture_default_str();
    cmd->add_option("--persistence", options.persistence, "simplification threshold (value units)")
        ->check(finiteIn(0, std::numeric_limits<double>::max()))
        ->capture_default_str();
    cmd->add_flag("--relative", options.relative, "--persistence is a fraction of the value range");
    common.add(*cmd, "worker threads (default: all cores)");
    cmd->add_option("--pairs", options.pairsCsv, "write the persistence pairs of the unsimplified tree (CSV)")
        ->check(fileName());
    cmd->add_option("--curve", options.curveCsv, "write the persistence curve: pairs with persistence >= t (CSV)")
        ->check(fileName());
    cmd->add_option("--tree-json", options.treeJson, "write the simplified tree (JSON)")->check(fileName());
    cmd->add_option("--segments", options.segmentsRaw, "write the segment id of every voxel (uint32 raw)")
        ->check(fileName());
    cmd->add_option("--nodes", options.nodesCsv, "write the unsimplified tree's nodes (CSV, TTK's columns)")
        ->check(fileName());
    cmd->add_option("--arcs", options.arcsCsv, "write the unsimplified tree's arcs (CSV, TTK's columns)")
        ->check(fileName());
    cmd->add_option("--histogram-bins", options.histogramBins, "bins of each segment's histogram in the JSON")
        ->check(CLI::Range(1, 65536))
        ->capture_default_str();
  }
  int run(Progress& progress) {
    options.volumeFile.layout = layoutFrom(dims, type);
    options.volumeFile.gridName = grid;
    options.tree = treeFrom(tree);
    if (!parseMeshConvention(mesh, options.mesh))
      throw InputError("--mesh: unknown mesh '" + mesh + "' (freudenthal or trilinear)");
    return runAnalyze(options, progress);
  }
};

struct GenerateCommand {
  GenerateOptions options;
  std::vector<int64_t> dims;
  std::string type = "uint8";
  int64_t size = 0;
  CLI::App* cmd = nullptr;

  void add(CLI::App& app, CommonOptions& common) {
    cmd = app.add_subcommand("generate", "write a synthetic volume (gaussians, phantom or noise)");
    cmd->add_option("name", options.recipe.name, "gaussians, phantom or noise")->required();
    cmd->add_option("-o,--output", options.output, "raw file to write")->required();
    cmd->add_option("--dims", dims, "X,Y,Z (default 64,64,64)")->delimiter(',')->expected(3)->check(dimension());
    cmd->add_option("--size", size, "N for an N^3 volume")->check(dimension());
    cmd->add_option("--type", type, "value type")->capture_default_str();
    cmd->add_option("--seed", options.recipe.seed, "random seed (a whole number >= 0)")
        ->check(nonNegativeWhole())
        ->capture_default_str();
    cmd->add_option("--count", options.recipe.count, "gaussians: number of bumps")->capture_default_str();
    cmd->add_option("--noise", options.recipe.noise, "noise amplitude, fraction of the value range")
        ->check(finiteIn(0, 1))
        ->capture_default_str();
    cmd->add_option("--levels", options.recipe.levels, "noise: number of distinct values")->capture_default_str();
    common.add(*cmd, "worker threads (default: all cores)");
  }
  int run(Progress& progress) {
    if (!dims.empty() && cmd->count("--size")) throw InputError("generate: give --dims or --size, not both");
    if (cmd->count("--size")) options.recipe.dims = {size, size, size};
    if (!dims.empty()) options.recipe.dims = {dims[0], dims[1], dims[2]};
    if (!parseScalarType(type, options.recipe.type)) throw InputError("--type: unknown value type '" + type + "'");
    return runGenerate(options, progress);
  }
};

struct RenderCommand {
  RenderOptions options;
  SceneArguments scene;
  int passes = 0, width = 0, height = 0;
  double step = 0;
  CLI::App* cmd = nullptr;

  void add(CLI::App& app, CommonOptions& common) {
    cmd = app.add_subcommand("render", "render a scene (JSON) to a PNG (8-bit sRGB) or EXR (float) image");
    scene.add(*cmd, options.scenePath, options.dataDir, true);
    cmd->add_option("-o,--output", options.output, "image to write: .png or .exr")->required();
    cmd->add_option("--passes", passes, "jittered passes averaged (default: the scene's)")
        ->check(CLI::Range(1, 1 << 16));
    cmd->add_option("--width", width, "image width (default: the scene's)")->check(CLI::Range(1, 16384));
    cmd->add_option("--height", height, "image height (default: the scene's)")->check(CLI::Range(1, 16384));
    cmd->add_option("--step", step, "sample distance in voxels (default: the scene's)")->check(finiteIn(1e-6, 1e6));
    common.add(*cmd, "worker threads (default: all cores)");
  }
  int run(Progress& progress) {
    options.scenePath = sceneArgument(options.scenePath);
    options.volumeFile = scene.volumeFile();
    if (passes > 0) options.passes = passes;
    if (width > 0) options.width = width;
    if (height > 0) options.height = height;
    if (cmd->count("--step")) options.step = step;
    return runRender(options, progress);
  }
};

struct ExportCommand {
  ExportCommandOptions options;
  SceneArguments scene;
  CLI::App* cmd = nullptr;

  void add(CLI::App& app, CommonOptions& common) {
    cmd = app.add_subcommand("export", "write what a scene shows as an OpenVDB file (for Blender)");
    scene.add(*cmd, options.scenePath, options.dataDir, true);
    cmd->add_option("-o,--output", options.output, ".vdb file to write")->required();
    cmd->add_flag("--per-segment", options.perSegment, "also a float mask grid segment_<id> per shown segment");
    common.add(*cmd, "worker threads (default: all cores)");
  }
  int run(Progress& progress) {
    options.scenePath = sceneArgument(options.scenePath);
    options.volumeFile = scene.volumeFile();
    return runExport(options, progress);
  }
};

struct ViewCommand {
  ViewerOptions options;
  SceneArguments scene;
  CLI::App* cmd = nullptr;

  void add(CLI::App& app, CommonOptions& common) {
    cmd = app.add_subcommand("view", "open the interactive window on a scene or a volume");
    scene.add(*cmd, options.path, options.dataDir, false);
    cmd->add_option("--script", options.scriptPath, "run these steps, one a line, then quit (listed below)");
    cmd->add_option("--width", options.width, "window width")->check(CLI::Range(64, 8192))->capture_default_str();
    cmd->add_option("--height", options.height, "window height")->check(CLI::Range(64, 8192))->capture_default_str();
    cmd->add_option("--threads", common.threads, "worker threads (default: all cores)")->check(nonNegativeWhole());
    cmd->add_flag("--stats", options.stats, "print frame rates and the time to the first image after each change");
    cmd->footer("Script steps (--script; each waits for the work before it; # starts a comment line):\n" +
                scriptReference());
  }
  int run() {
    options.path = sceneArgument(options.path);
    options.volumeFile = scene.volumeFile();
    return runViewer(options);
  }
};

int run(int argc, char** argv) {
  CLI::App app{"TopoVol: topology-guided volume exploration on CPUs"};
  app.require_subcommand(1);
  CommonOptions common;
  common.add(app, "worker threads (default: all cores); results do not depend on it");
  AnalyzeCommand analyze;
  GenerateCommand generate;
  RenderCommand render;
  ExportCommand exportCommand;
  ViewCommand view;
  analyze.add(app, common);
  generate.add(app, common);
  render.add(app, common);
  exportCommand.add(app, common);
  view.add(app, common);
  if (argc > 1 && argv[1][0] != '-') {  // CLI11 would say only "A subcommand is required"
    std::string known;
    bool found = false;
    for (const CLI::App* cmd : app.get_subcommands({})) {
      known += (known.empty() ? "" : ", ") + cmd->get_name();
      found = found || cmd->get_name() == argv[1];
    }
    if (!found) throw InputError("unknown command '" + std::string(argv[1]) + "' (" + known + ")");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    throw InputError(std::string(e.what()) + " (see topovol " +
                     (app.get_subcommands().empty() ? "" : app.get_subcommands().front()->get_name() + " ") +
                     "--help)");
  }
  std::unique_ptr<tbb::global_control> limit;
  if (common.threads > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, common.threads);

  Progress progress;
  const std::string command = app.get_subcommands().front()->get_name();
  StatusLine status("topovol " + command, progress, common.quiet || *view.cmd);
  if (*analyze.cmd) return analyze.run(progress);
  if (*exportCommand.cmd) return exportCommand.run(progress);
  if (*view.cmd) return view.run();
  if (*render.cmd) return render.run(progress);
  return generate.run(progress);
}

}  // namespace
}  // namespace topovol

int main(int argc, char** argv) {
  topovol::installSignalHandlers();
  try {
    return topovol::run(argc, argv);
  } catch (const topovol::Cancelled&) {
    const int signal = topovol::interruptSignal();
    std::cerr << "topovol: interrupted"
              << (signal == SIGINT    ? " (SIGINT)"
                  : signal == SIGTERM ? " (SIGTERM)"
                                      : "")
              << ": no output written\n";
    return signal ? 128 + signal : topovol::kExitInternal;
  } catch (const topovol::InputError& e) {
    std::cerr << "topovol: error: " << topovol::shortMessage(e.what()) << "\n";
    return topovol::kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {  // a path the user gave that the system refuses
    std::cerr << "topovol: error: " << topovol::shortMessage(e.path1().string() + ": " + e.code().message()) << "\n";
    return topovol::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "topovol: error: out of memory\n";
    return topovol::kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "topovol: internal error: " << topovol::shortMessage(e.what()) << "\n";
    return topovol::kExitInternal;
  }
}
