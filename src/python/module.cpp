// The `topovol` Python module's native part (`topovol._native`): the library's API over NumPy
// buffers. topovol/__init__.py gives it its Python shape (dtypes, array order, structured arrays).
// Long work runs with the GIL released and stops on Ctrl-C (see runInterruptible).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "render/output/output.h"
#include "render/renderer.h"
#include "render/scene/scene.h"
#include "src/analysis_files.h"
#include "topology/base/base.h"
#include "topology/topology.h"

namespace py = pybind11;
using namespace topovol;

namespace {

// Runs `work(progress)` on a thread of its own while this (Python's) thread, without the GIL,
// checks every 20 ms for a signal Python has received (Ctrl-C): then the work is cancelled, awaited,
// and the signal's exception (KeyboardInterrupt) raised. The work's own exception is rethrown.
template <class F> auto runInterruptible(F&& work) {
  using Result = decltype(work(std::declval<Progress&>()));
  Progress progress;
  std::optional<Result> result;
  std::exception_ptr failure;
  bool interrupted = false;
  {
    py::gil_scoped_release unlocked;
    std::atomic<bool> done{false};
    std::thread worker([&] {
      try {
        result.emplace(work(progress));
      } catch (...) {
        failure = std::current_exception();
      }
      done = true;
    });
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (done) break;
      py::gil_scoped_acquire locked;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        progress.cancel();
        break;
      }
    }
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

// Limits TBB to `threads` (None: all) for the work of one call.
std::unique_ptr<tbb::global_control> threadLimit(std::optional<int> threads) {
  if (!threads) return nullptr;
  if (*threads < 1) throw InputError("threads must be at least 1");
  return std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(*threads));
}

// A NumPy array of `Out` over `values`, which it keeps (no copy).
template <class Out, class T>
py::array_t<Out> ownedArray(LargeVector<T>&& values, const std::vector<py::ssize_t>& shape) {
  static_assert(sizeof(Out) == sizeof(T));
  auto* owner = new LargeVector<T>(std::move(values));
  py::capsule free(owner, [](void* p) { delete static_cast<LargeVector<T>*>(p); });
  return py::array_t<Out>(shape, reinterpret_cast<const Out*>(owner->data()), free);
}

// A view of a C-ordered (z, y, x), aligned buffer of `type` (topovol.analyze makes one); the memory
// check counts the tree.
Volume volumeFromBuffer(const py::buffer& buffer, const Dims& dims, const std::string& typeName, MeshConvention mesh) {
  ScalarType type;
  if (!parseScalarType(typeName, type)) throw InputError("array: dtype " + typeName + " is not one TopoVol keeps");
  const py::buffer_info info = buffer.request();
  Volume v = volumeView(dims, type, static_cast<const std::byte*>(info.ptr), "array",
                        {topologyBytesPerVoxel(mesh), "its tree"});
  // C order, where a stride matters (NumPy lets an axis of size 1 have any).
  const std::array<int64_t, 3> shape{dims[2], dims[1], dims[0]};
  auto stride = py::ssize_t(scalarTypeSize(type));
  bool ordered = info.itemsize == stride && info.ndim == 3;
  for (int axis = 2; ordered && axis >= 0; --axis) {
    ordered = info.shape[axis] == shape[axis] && (shape[axis] == 1 || info.strides[axis] == stride);
    stride *= py::ssize_t(shape[axis]);
  }
  if (!ordered || reinterpret_cast<std::uintptr_t>(info.ptr) % std::uintptr_t(info.itemsize) != 0)
    throw InputError("array: not a C-ordered, aligned (z, y, x) array of " + typeName);
  checkFiniteValues(v, "array");
  return v;
}

// The tree of one volume; simplify() segments it at a threshold.
struct Analysis {
  py::object array;  // the one `volume` views
  std::shared_ptr<const Volume> volume;
  std::shared_ptr<const Topology> topology;

  template <class W> std::string text(W write) const {
    std::ostringstream out;
    write(out);
    return out.str();
  }
};

struct Simplified {
  py::array_t<uint32_t> segments;  // (z, y, x)
  std::string treeJson;
  double threshold = 0;
};

struct Segments {
  Segmentation segmentation;
  std::string treeJson;
  double threshold = 0;
};

Segments simplify(const Analysis& a, double persistence, bool relative) {
  if (persistence < 0 || (relative && persistence > 1))
    throw InputError(std::string("threshold must be >= 0") + (relative ? " and <= 1 when relative" : ""));
  Segments out;
  out.segmentation = segmentTopology(*a.topology, persistence, relative, &out.threshold);
  out.treeJson = a.text([&](std::ostream& o) { writeTreeJson(*a.topology, out.segmentation, *a.volume, 32, o); });
  return out;
}

// A scene from its JSON text, or from a file when `path` is given.
Scene sceneOf(const std::string& text, const std::string& path, const std::vector<std::string>& dataDirs) {
  return path.empty() ? parseScene(text, "scene", dataDirs) : loadSceneOrVolume(path, dataDirs);
}

py::array_t<float> render(const std::string& text, const std::string& path, const std::vector<std::string>& dataDirs,
                          std::optional<int> width, std::optional<int> height, std::optional<int> passes,
                          std::optional<int> threads) {
  Scene scene = sceneOf(text, path, dataDirs);
  if (width) scene.render.width = *width;
  if (height) scene.render.height = *height;
  if (passes) scene.render.passes = *passes;
  for (const int* n : {&scene.render.width, &scene.render.height, &scene.render.passes})
    if (*n < 1) throw InputError("width, height and passes must be at least 1");
  const auto limit = threadLimit(threads);
  Image image = runInterruptible([&](Progress& progress) {
    SceneData data = prepareScene(scene, progress, Resegment::No);
    completeScene(scene, data);
    Renderer renderer(data.volume, data.segmentation, scene);
    for (int p = 0; p < scene.render.passes; ++p) {
      progress.check();
      renderer.renderPass();
    }
    return renderer.image();
  });
  py::array_t<float> out({py::ssize_t(image.height), py::ssize_t(image.width), py::ssize_t(4)});
  float* rgba = out.mutable_data();
  for (size_t p = 0; p < image.alpha.size(); ++p) {
    std::copy_n(image.rgb.data() + 3 * p, 3, rgba + 4 * p);
    rgba[4 * p + 3] = image.alpha[p];
  }
  return out;
}

}  // namespace

PYBIND11_MODULE(_native, m) {
  m.doc() = "TopoVol's library: volumes, their trees and segments, rendering and export";
  // Bad input: topovol.Error, a ValueError, with the command line's one-line message.
  static py::exception<InputError> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(error.ptr(), shortMessage(e.what()).c_str());
    } catch (const Cancelled&) {
      PyErr_SetString(PyExc_KeyboardInterrupt, "cancelled");
    }
  });

  m.def("load", [](const std::string& path) {
    Volume v = runInterruptible([&](Progress&) { return loadVolumeFile(path); });
    const Dims d = v.dims;
    py::dict info;
    info["type"] = std::string(scalarTypeName(v.type));
    info["dims"] = std::vector<int64_t>{d[0], d[1], d[2]};
    info["spacing"] = std::vector<double>(v.spacing.begin(), v.spacing.end());
    info["origin"] = std::vector<double>(v.origin.begin(), v.origin.end());
    info["bytes"] = ownedArray<uint8_t>(std::move(v.bytes), {py::ssize_t(v.voxelCount() * scalarTypeSize(v.type))});
    return info;
  });

  py::class_<Analysis>(m, "Analysis")
      .def("pairs_csv",
           [](const Analysis& a) { return a.text([&](std::ostream& o) { writePairsCsv(*a.topology, o); }); })
      .def("curve_csv",
           [](const Analysis& a) { return a.text([&](std::ostream& o) { writeCurveCsv(*a.topology, o); }); })
      .def("nodes_csv",
           [](const Analysis& a) { return a.text([&](std::ostream& o) { writeNodesCsv(*a.topology, *a.volume, o); }); })
      .def("arcs_csv",
           [](const Analysis& a) { return a.text([&](std::ostream& o) { writeArcsCsv(a.topology->tree, *a.volume, o); }); })
      .def("simplify", [](const Analysis& a, double t, bool relative) {
        Segments s = runInterruptible([&](Progress&) { return simplify(a, t, relative); });
        const Dims& d = a.volume->dims;
        return Simplified{ownedArray<uint32_t>(std::move(s.segmentation.voxelSegment),
                                               {py::ssize_t(d[2]), py::ssize_t(d[1]), py::ssize_t(d[0])}),
                          std::move(s.treeJson), s.threshold};
      });

  py::class_<Simplified>(m, "Simplified")
      .def_readonly("segments", &Simplified::segments)
      .def_readonly("tree_json", &Simplified::treeJson)
      .def_readonly("threshold", &Simplified::threshold);

  m.def("analyze", [](const py::buffer& buffer, std::array<int64_t, 3> dims, const std::string& type,
                      const std::string& tree, const std::string& mesh, std::optional<int> threads) {
    TreeType treeType;
    MeshConvention meshConvention;
    if (!parseTreeType(tree, treeType))
      throw InputError("tree: '" + shortText(tree) + "' is not join, split or contour");
    if (!parseMeshConvention(mesh, meshConvention))
      throw InputError("mesh: '" + shortText(mesh) + "' is not freudenthal or trilinear");
    auto volume = std::make_shared<const Volume>(volumeFromBuffer(buffer, dims, type, meshConvention));
    const auto limit = threadLimit(threads);
    Topology topology = runInterruptible(
        [&](Progress& progress) { return computeTopology(*volume, treeType, meshConvention, progress); });
    return Analysis{buffer, volume, std::make_shared<const Topology>(std::move(topology))};
  });

  m.def("render", &render);
  m.def("export", [](const std::string& text, const std::string& path, const std::vector<std::string>& dataDirs,
                     const std::string& output, bool perSegment) {
    if (std::filesystem::path(output).extension() != ".vdb")
      throw InputError(output + ": the export is an OpenVDB file: name it .vdb");
    checkOutputPath(output);
    Scene scene = sceneOf(text, path, dataDirs);
    runInterruptible([&](Progress& progress) {
      SceneData data = prepareScene(scene, progress, Resegment::No);
      completeScene(scene, data);
      ExportOptions options;
      options.perSegment = perSegment;
      return exportVdb(scene, data, output, options).size();
    });
  });
}
