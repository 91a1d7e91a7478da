// NIfTI to dense volume, through nifti2_io.
#include "topology/input/nifti_volume.h"

#include <nifti2_io.h>

#include <cmath>
#include <memory>

#include "topology/base/base.h"
#include "topology/input/raw_io.h"

namespace topovol {

namespace {

struct ImageDeleter {
  void operator()(nifti_image* image) const { nifti_image_free(image); }
};
using ImagePtr = std::unique_ptr<nifti_image, ImageDeleter>;

bool scalarTypeOfNifti(int datatype, ScalarType& type) {
  switch (datatype) {
    case DT_UINT8:
      type = ScalarType::UInt8;
      return true;
    case DT_INT8:
      type = ScalarType::Int8;
      return true;
    case DT_UINT16:
      type = ScalarType::UInt16;
      return true;
    case DT_INT16:
      type = ScalarType::Int16;
      return true;
    case DT_UINT32:
      type = ScalarType::UInt32;
      return true;
    case DT_INT32:
      type = ScalarType::Int32;
      return true;
    case DT_FLOAT32:
      type = ScalarType::Float32;
      return true;
    case DT_FLOAT64:
      type = ScalarType::Float64;
      return true;
    default:
      return false;
  }
}

// The header's voxel frame: the sform if set, else the qform, else pixdim alone.
void setFrame(const nifti_image& image, Volume& volume, const std::string& path) {
  const nifti_dmat44* m = image.sform_code > 0 ? &image.sto_xyz : image.qform_code > 0 ? &image.qto_xyz : nullptr;
  const char* source = image.sform_code > 0 ? "sform" : image.qform_code > 0 ? "qform" : "pixdim";
  for (int a = 0; a < 3; ++a) {
    const double length = m ? std::hypot(m->m[0][a], m->m[1][a], m->m[2][a]) : std::fabs(image.pixdim[a + 1]);
    if (!(std::isfinite(length) && length > 0))
      throw InputError(path + ": " + source + ": axis " + std::to_string(a) + " has spacing " + shortNumber(length) +
                       "; it must be finite and positive");
    volume.spacing[a] = length;
    if (m) volume.origin[a] = m->m[a][3];
  }
  if (!std::isfinite(volume.origin[0] + volume.origin[1] + volume.origin[2]))
    throw InputError(path + ": " + source + ": the origin is not finite");
}

// values[i] * slope + intercept into a volume of floating type.
template <class From, class To> void scaleInto(const From* values, To* out, int64_t n, double slope, double intercept) {
  for (int64_t i = 0; i < n; ++i) out[i] = static_cast<To>(double(values[i]) * slope + intercept);
}

// Reads the image data into `target` (sized by the header) and swaps its bytes if the file's order
// is not the host's. (The library's nifti_read_buffer would set NaN and Inf to 0, and
// nifti_read_collapsed_image frees `target`'s buffer on a short read.)
void readImageData(const std::string& path, Volume& target) {
  nifti_image* opened = nullptr;
  char mode[] = "rb";
  znzFile file = nifti_image_open(path.c_str(), mode, &opened);
  const ImagePtr image(opened);
  if (!image || znz_isnull(file)) throw InputError(path + ": the image data cannot be opened");
  const auto bytes = static_cast<int64_t>(target.bytes.size());
  const bool read = image->nvox * image->nbyper == bytes && znzseek(file, image->iname_offset, SEEK_SET) >= 0 &&
                    znzread(target.bytes.data(), 1, std::size_t(bytes), file) == std::size_t(bytes);
  znzclose(file);
  if (read && image->nbyper > 1 && image->byteorder != nifti_short_order())
    nifti_swap_Nbytes(image->nvox, image->nbyper, target.bytes.data());
  if (!read)
    throw InputError(path + ": the image data are truncated or unreadable (" + std::to_string(bytes) +
                     " bytes expected from byte " + std::to_string(image->iname_offset) + ")");
}

}  // namespace

Volume readNiftiVolume(const std::string& path, const WorkAfterLoad& work) {
  checkRegularFile(path, "volume file");
  nifti_set_debug_level(0);
  const ImagePtr header(nifti_image_read(path.c_str(), 0));
  if (!header) throw InputError(path + ": not a readable NIfTI-1 or NIfTI-2 header");
  if (header->iname && std::string(header->iname) != path) try {
      checkRegularFile(header->iname, "image file");
    } catch (const InputError& e) {
      throw InputError(path + ": image file: " + e.what());
    }
  ScalarType type;
  if (!scalarTypeOfNifti(header->datatype, type))
    throw InputError(path + ": datatype: " + nifti_datatype_string(header->datatype) +
                     " is not one TopoVol keeps (int8 to int32, uint8 to uint32, float32, float64)");
  const int64_t* dim = header->dim;
  for (int a = 4; a <= dim[0] && a < 8; ++a)
    if (dim[a] != 1)
      throw InputError(path + ": dim[" + std::to_string(a) + "] is " + std::to_string(dim[a]) +
                       "; TopoVol reads scalar volumes of at most three dimensions");
  Dims dims{1, 1, 1};
  for (int a = 0; a < 3 && a < dim[0]; ++a) dims[a] = dim[a + 1];
  checkDims(dims, path);
  const double slope = header->scl_slope, intercept = header->scl_inter;
  const bool scaled = std::isfinite(slope) && slope != 0 && !(slope == 1 && intercept == 0);
  const ScalarType kept = !scaled ? type
                          : (type == ScalarType::Int32 || type == ScalarType::UInt32 || type == ScalarType::Float64)
                              ? ScalarType::Float64
                              : ScalarType::Float32;
  // Scaled data is read in its own type first, then converted: count that copy with the volume.
  WorkAfterLoad withCopy = work;
  if (scaled) {
    withCopy.bytesPerVoxel += double(scalarTypeSize(type));
    withCopy.what = work.what.empty() ? "the unscaled copy" : work.what + " and the unscaled copy";
  }
  Volume volume = makeVolume(dims, kept, path, withCopy);
  setFrame(*header, volume, path);
  Volume stored = scaled ? makeVolume(dims, type, path) : Volume{};
  Volume& target = scaled ? stored : volume;
  readImageData(path, target);
  if (scaled)
    visitValues(stored, [&](const auto* values) {
      if (kept == ScalarType::Float64)
        scaleInto(values, volume.data<double>(), volume.voxelCount(), slope, intercept);
      else
        scaleInto(values, volume.data<float>(), volume.voxelCount(), slope, intercept);
    });
  checkFiniteValues(volume, path);
  return volume;
}

}  // namespace topovol
