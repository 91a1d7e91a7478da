// The topovol command line: parses arguments into each command's options, shows progress, stops
// cleanly on SIGINT/SIGTERM, and maps errors to exit statuses (0 ok, 2 bad usage or input,
// 1 internal error, 128 + N after signal N). CLI11 is compiled here only.
#include <csignal>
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

// --dims X,Y,Z --type T for raw files named otherwise.
void addVolumeOptions(CLI::App& cmd, std::vector<int64_t>& dims, std::string& type, std::string& grid) {
  cmd.add_option("--dims", dims, "X,Y,Z of a raw file whose name does not state them")->delimiter(',')->expected(3);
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

int run(int argc, char** argv) {
  CLI::App app{"TopoVol: topology-guided volume exploration on CPUs"};
  app.require_subcommand(1);
  int threads = 0;
  bool quiet = false;
  app.add_option("--threads", threads, "worker threads (default: all cores); results do not depend on it")
      ->check(nonNegativeWhole());
  app.add_flag("-q,--quiet", quiet, "no progress line on the terminal");
  auto common = [&](CLI::App& cmd) {
    cmd.add_option("--threads", threads, "worker threads (default: all cores)")->check(nonNegativeWhole());
    cmd.add_flag("-q,--quiet", quiet, "no progress line on the terminal");
  };

  // analyze
  AnalyzeOptions analyze;
  std::vector<int64_t> dims;
  std::string type, grid, tree = "contour", mesh = "freudenthal";
  CLI::App* a = app.add_subcommand("analyze", "compute the tree, persistence pairs and the simplified segmentation");
  a->add_option("volume", analyze.volumePath, "volume file (.raw named <name>_<X>x<Y>x<Z>_<type>.raw, or .vdb)")
      ->required();
  addVolumeOptions(*a, dims, type, grid);
  a->add_option("--tree", tree, "join, split or contour")->capture_default_str();
  a->add_option("--mesh", mesh, "freudenthal (TTK's triangulation) or trilinear (the rendered interpolant)")
      ->capture_default_str();
  a->add_option("--persistence", analyze.persistence, "simplification threshold (value units)")
      ->check(finiteIn(0, std::numeric_limits<double>::max()))
      ->capture_default_str();
  a->add_flag("--relative", analyze.relative, "--persistence is a fraction of the value range");
  common(*a);
  a->add_option("--pairs", analyze.pairsCsv, "write the persistence pairs of the unsimplified tree (CSV)");
  a->add_option("--curve", analyze.curveCsv, "write the persistence curve: pairs with persistence >= t (CSV)");
  a->add_option("--tree-json", analyze.treeJson, "write the simplified tree (JSON)");
  a->add_option("--segments", analyze.segmentsRaw, "write the segment id of every voxel (uint32 raw)");
  a->add_option("--nodes", analyze.nodesCsv, "write the unsimplified tree's nodes (CSV, TTK's columns)");
  a->add_option("--arcs", analyze.arcsCsv, "write the unsimplified tree's arcs (CSV, TTK's columns)");
  a->add_option("--histogram-bins", analyze.histogramBins, "bins of each segment's histogram in the JSON")
      ->check(CLI::Range(1, 65536))
      ->capture_default_str();

  // generate
  GenerateOptions gen;
  std::vector<int64_t> genDims;
  std::string genType = "uint8";
  int64_t size = 0;
  CLI::App* g = app.add_subcommand("generate", "write a synthetic volume (gaussians, phantom or noise)");
  g->add_option("name", gen.recipe.name, "gaussians, phantom or noise")->required();
  g->add_option("-o,--output", gen.output, "raw file to write")->required();
  g->add_option("--dims", genDims, "X,Y,Z (default 64,64,64)")->delimiter(',')->expected(3);
  g->add_option("--size", size, "N for an N^3 volume");
  g->add_option("--type", genType, "value type")->capture_default_str();
  g->add_option("--seed", gen.recipe.seed, "random seed (a whole number >= 0)")
      ->check(nonNegativeWhole())
      ->capture_default_str();
  g->add_option("--count", gen.recipe.count, "gaussians: number of bumps")->capture_default_str();
  g->add_option("--noise", gen.recipe.noise, "noise amplitude, fraction of the value range")
      ->check(finiteIn(0, 1))
      ->capture_default_str();
  g->add_option("--levels", gen.recipe.levels, "noise: number of distinct values")->capture_default_str();
  common(*g);

  // render
  RenderOptions render;
  int passes = 0, width = 0, height = 0;
  double step = 0;
  CLI::App* r = app.add_subcommand("render", "render a scene (JSON) to a PNG (8-bit sRGB) or EXR (float) image");
  r->add_option("scene", render.scenePath, "scene file (see README, \"Scene files\"), or a bundled scene's name")
      ->required();
  r->add_option("-o,--output", render.output, "image to write: .png or .exr")->required();
  r->add_option("--passes", passes, "jittered passes averaged (default: the scene's)")->check(CLI::Range(1, 1 << 16));
  r->add_option("--width", width, "image width (default: the scene's)")->check(CLI::Range(1, 16384));
  r->add_option("--height", height, "image height (default: the scene's)")->check(CLI::Range(1, 16384));
  r->add_option("--step", step, "sample distance in voxels (default: the scene's)")->check(finiteIn(1e-6, 1e6));
  r->add_option("--data", render.dataDir, "folder to look for the scene's volume in (also $TOPOVOL_DATA)");
  common(*r);

  // export
  ExportCommandOptions exportOptions;
  CLI::App* x = app.add_subcommand("export", "write what a scene shows as an OpenVDB file (for Blender)");
  x->add_option("scene", exportOptions.scenePath, "scene file (see README, \"Scene files\"), or a bundled scene's name")
      ->required();
  x->add_option("-o,--output", exportOptions.output, ".vdb file to write")->required();
  x->add_flag("--per-segment", exportOptions.perSegment, "also a float mask grid segment_<id> per shown segment");
  x->add_option("--data", exportOptions.dataDir, "folder to look for the scene's volume in (also $TOPOVOL_DATA)");
  common(*x);

  // view
  ViewerOptions view;
  CLI::App* w = app.add_subcommand("view", "open the interactive window on a scene or a volume");
  w->add_option("path", view.path,
                "scene file (see README, \"Scene files\"), a bundled scene's name, or a volume file");
  w->add_option("--script", view.scriptPath, "run these steps, one a line, then quit (listed below)");
  w->add_option("--data", view.dataDir, "folder to look for the scene's volume in (also $TOPOVOL_DATA)");
  w->add_option("--width", view.width, "window width")->check(CLI::Range(64, 8192))->capture_default_str();
  w->add_option("--height", view.height, "window height")->check(CLI::Range(64, 8192))->capture_default_str();
  w->add_option("--threads", threads, "worker threads (default: all cores)")->check(nonNegativeWhole());
  w->add_flag("--stats", view.stats, "print frame rates and the time to the first image after each change");
  w->footer("Script steps (--script; each waits for the work before it; # starts a comment line):\n" +
            scriptReference());

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int status = app.exit(e);
    return status == 0 ? kExitOk : kExitBadInput;
  }
  std::unique_ptr<tbb::global_control> limit;
  if (threads > 0) limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);

  Progress progress;
  const std::string command = app.get_subcommands().front()->get_name();
  StatusLine status("topovol " + command, progress, quiet || *w);
  if (*a) {
    analyze.volumeFile.layout = layoutFrom(dims, type);
    analyze.volumeFile.gridName = grid;
    analyze.tree = treeFrom(tree);
    if (!parseMeshConvention(mesh, analyze.mesh))
      throw InputError("--mesh: unknown mesh '" + mesh + "' (freudenthal or trilinear)");
    return runAnalyze(analyze, progress);
  }
  if (*x) {
    exportOptions.scenePath = sceneArgument(exportOptions.scenePath);
    return runExport(exportOptions, progress);
  }
  if (*w) {
    view.path = sceneArgument(view.path);
    return runViewer(view);
  }
  if (*r) {
    render.scenePath = sceneArgument(render.scenePath);
    if (passes > 0) render.passes = passes;
    if (width > 0) render.width = width;
    if (height > 0) render.height = height;
    if (r->count("--step")) render.step = step;
    return runRender(render, progress);
  }
  if (!genDims.empty() && g->count("--size")) throw InputError("generate: give --dims or --size, not both");
  if (g->count("--size")) gen.recipe.dims = {size, size, size};
  if (!genDims.empty()) gen.recipe.dims = {genDims[0], genDims[1], genDims[2]};
  if (!parseScalarType(genType, gen.recipe.type)) throw InputError("--type: unknown value type '" + genType + "'");
  return runGenerate(gen, progress);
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
    std::cerr << "topovol: error: " << e.what() << "\n";
    return topovol::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "topovol: error: out of memory\n";
    return topovol::kExitInternal;
  } catch (const std::exception& e) {
    std::cerr << "topovol: internal error: " << e.what() << "\n";
    return topovol::kExitInternal;
  }
}
