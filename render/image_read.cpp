// Reading linear images (EXR) through OpenImageIO: rendered images to compare, environment maps.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "render/image.h"
#include "topology/base/base.h"
#include "topology/input/input.h"

namespace topovol {

Image readLinearImage(const std::string& path) {
  checkRegularFile(path, "EXR file");
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read the EXR file (" + shortMessage(OIIO::geterror()) + ")");
  if (std::string(in->format_name()) != "openexr") throw InputError(path + ": not an EXR file");
  const OIIO::ImageSpec& spec = in->spec();
  const int64_t pixels = int64_t(spec.width) * int64_t(spec.height);
  if (spec.width < 1 || spec.height < 1 || spec.depth != 1 || spec.nchannels < 1)
    throw InputError(path + ": not a 2D image with channels");
  if (pixels > kMostImagePixels)
    throw InputError(path + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                     " pixels, more than an image can have here (" + std::to_string(kMostImagePixels) + ")");
  const int channels = spec.nchannels >= 3 ? 3 : 1;
  checkMemory(double(pixels) * (4 + channels) * sizeof(float), path, "its pixels");
  std::vector<float> read(size_t(pixels) * size_t(channels));
  if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, read.data()))
    throw InputError(path + ": cannot read the EXR file (" + shortMessage(in->geterror()) + ")");
  Image out(spec.width, spec.height);
  std::fill(out.alpha.begin(), out.alpha.end(), 1.0f);  // what a file holds is opaque
  for (size_t p = 0; p < size_t(pixels); ++p)
    for (int c = 0; c < 3; ++c) out.rgb[3 * p + size_t(c)] = read[p * size_t(channels) + size_t(channels == 3 ? c : 0)];
  return out;
}

}  // namespace topovol
