// PNG and EXR files through OpenImageIO, each through a temporary file.
#include "render/output/image_file.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "render/scene/scene.h"
#include "topology/base/base.h"
#include "topology/input/input.h"

namespace topovol {

void checkImagePath(const std::string& path) {
  const std::string e = lowercaseExtension(path);
  if (e != ".png" && e != ".exr") throw InputError(path + ": the image must be .png or .exr");
  checkOutputPath(path);
}

namespace {

// Writes width x height x 3 values of `type` to `path` through a temporary file beside it. The
// image is encoded in memory and written by us, so that a failed write (a full disk) is seen:
// OpenImageIO's PNG writer does not report one.
void writeAtomically(int width, int height, OIIO::TypeDesc type, const void* pixels, bool srgb,
                     const std::string& path) {
  checkImagePath(path);
  const bool png = lowercaseExtension(path) == ".png";
  auto fail = [&](const std::string& why) { throw InputError(path + ": cannot write the image (" + why + ")"); };
  auto out = OIIO::ImageOutput::create(path);
  if (!out) fail(OIIO::geterror());
  std::vector<unsigned char> encoded;
  OIIO::Filesystem::IOVecOutput memory(encoded);
  if (!out->supports("ioproxy") || !out->set_ioproxy(&memory)) fail("the format cannot be encoded in memory");
  OIIO::ImageSpec spec(width, height, 3, png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  spec.attribute("oiio:ColorSpace", srgb || png ? "sRGB" : "Linear");
  spec.attribute("Software", "TopoVol");
  bool ok = out->open(path, spec);
  if (ok) ok = out->write_image(type, pixels);
  ok = out->close() && ok;
  if (!ok) fail(out->geterror());
  TemporaryFile temp(path);
  std::ofstream file(temp.path(), std::ios::binary);
  file.write(reinterpret_cast<const char*>(encoded.data()), std::streamsize(encoded.size()));
  file.close();
  if (!file) fail(std::string("writing failed: ") + std::strerror(errno));
  temp.sync();
  temp.rename();
}

}  // namespace

void writeImage(const Image& image, const std::string& path) {
  if (lowercaseExtension(path) == ".png") {
    const std::vector<uint8_t> bytes = toSrgb8(image);
    writeAtomically(image.width, image.height, OIIO::TypeDesc::UINT8, bytes.data(), true, path);
  } else {
    writeAtomically(image.width, image.height, OIIO::TypeDesc::FLOAT, image.rgb.data(), false, path);
  }
}

void writeSrgbBytes(int width, int height, const std::vector<uint8_t>& rgb, const std::string& path) {
  writeAtomically(width, height, OIIO::TypeDesc::UINT8, rgb.data(), true, path);
}

}  // namespace topovol
