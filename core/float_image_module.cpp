// pbgi_float_image_module: float images through OpenImageIO (see core/float_image_module.h).
#include "core/float_image_module.h"

#include <OpenImageIO/imageio.h>

namespace {

std::string write(const std::string& path, int width, int height, const float* rgb) {
  auto out = OIIO::ImageOutput::create(path);
  if (!out) return "cannot create an image writer: " + OIIO::geterror();
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::FLOAT);
  spec.attribute("compression", "zip");
  if (out->open(path, spec) && out->write_image(OIIO::TypeDesc::FLOAT, rgb) && out->close()) return "";
  return "cannot write image: " + out->geterror();
}

std::string read(const std::string& path, int& width, int& height, std::vector<float>& rgb) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) return "cannot read image: " + OIIO::geterror();
  const OIIO::ImageSpec& spec = in->spec();
  width = spec.width;
  height = spec.height;
  rgb.assign(static_cast<std::size_t>(width) * height * 3, 0.0f);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, rgb.data())) return "cannot decode image: " + in->geterror();
  return "";
}

const pbgi::FloatImageModule kModule{write, read};

}  // namespace

extern "C" const pbgi::FloatImageModule* pbgi_float_image_module() { return &kModule; }
