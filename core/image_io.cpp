#include "core/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/error.h"

namespace pbgi {
namespace {

std::string lowercase_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// A sibling of `path` with the same extension (OpenImageIO picks the writer by extension).
std::string temporary_sibling(const std::string& path) {
  std::filesystem::path p(path);
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "literal" + std::string&&.
  std::string name(".");
  name += p.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += p.extension().string();
  return (p.parent_path() / name).string();
}

void write_pixels(const std::string& path, int width, int height, OIIO::TypeDesc type, const void* data) {
  std::string tmp = temporary_sibling(path);
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) throw InputError(path + ": cannot create an image writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(width, height, 3, type);
  if (type == OIIO::TypeDesc::FLOAT) spec.attribute("compression", "zip");
  bool ok = out->open(tmp, spec) && out->write_image(type, data) && out->close();
  if (!ok) {
    std::string why = out->geterror();
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write image: " + why);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write image: " + ec.message());
  }
}

}  // namespace

ImageFormat image_format_for(const std::string& path) {
  std::string ext = lowercase_extension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  throw InputError(path + ": unsupported output format '" + ext + "' (use .png or .exr)");
}

void write_png8(const std::string& path, const Image8& image) {
  write_pixels(path, image.width, image.height, OIIO::TypeDesc::UINT8, image.rgb.data());
}

void write_image(const std::string& path, const Image& image) {
  if (image_format_for(path) == ImageFormat::Png) {
    write_png8(path, to_srgb8(image));
    return;
  }
  write_pixels(path, image.width, image.height, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

Image8 read_png8(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image8 out{spec.width, spec.height, std::vector<std::uint8_t>(static_cast<std::size_t>(spec.width) * spec.height * 3)};
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, out.rgb.data()))
    throw InputError(path + ": cannot decode image: " + in->geterror());
  return out;
}

Image read_float_image(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Image out(spec.width, spec.height);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::FLOAT, out.pixels.data()))
    throw InputError(path + ": cannot decode image: " + in->geterror());
  return out;
}

}  // namespace pbgi
