#include "core/image_io.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>

#include "core/error.h"
#include "core/float_image_module.h"
#include "core/png_codec.h"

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

// Writes through a temporary sibling renamed onto `path`: `write_to(tmp)` returns "" or why it
// failed.
template <class WriteTo>
void write_atomically(const std::string& path, WriteTo write_to) {
  std::string tmp = temporary_sibling(path);
  std::string why = write_to(tmp);
  if (!why.empty()) {
    std::remove(tmp.c_str());
    throw InputError(path + ": " + why);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write image: " + ec.message());
  }
}

// The float image module, loaded on first use (core/float_image_module.h). Throws InputError
// naming `path` when it cannot be loaded.
const FloatImageModule& float_image_module(const std::string& path) {
  static std::once_flag once;
  static const FloatImageModule* module = nullptr;
  static std::string problem;
  std::call_once(once, [] {
    const char* module_path = pbgi_float_image_module_path();
    void* handle = ::dlopen(module_path, RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      problem = ::dlerror();
      return;
    }
    auto entry = reinterpret_cast<const FloatImageModule* (*)()>(::dlsym(handle, kFloatImageModuleSymbol));
    if (entry == nullptr) problem = std::string(module_path) + ": no " + kFloatImageModuleSymbol;
    else module = entry();
  });
  if (module == nullptr) throw InputError(path + ": cannot load the float image module (OpenImageIO): " + problem);
  return *module;
}

}  // namespace

ImageFormat image_format_for(const std::string& path) {
  std::string ext = lowercase_extension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  throw InputError(path + ": unsupported output format '" + ext + "' (use .png or .exr)");
}

void write_png8(const std::string& path, const Image8& image) {
  const std::vector<std::uint8_t> bytes = encode_png8(image);
  write_atomically(path, [&](const std::string& tmp) -> std::string {
    std::FILE* file = std::fopen(tmp.c_str(), "wb");
    if (file == nullptr) return std::string("cannot write image: ") + std::strerror(errno);
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    const int saved = errno;
    if (std::fclose(file) != 0 || !written) return std::string("cannot write image: ") + std::strerror(written ? errno : saved);
    return "";
  });
}

void write_image(const std::string& path, const Image& image) {
  if (image_format_for(path) == ImageFormat::Png) {
    write_png8(path, to_srgb8(image));
    return;
  }
  const FloatImageModule& module = float_image_module(path);
  write_atomically(path, [&](const std::string& tmp) {
    return module.write(tmp, image.width, image.height, &image.pixels.data()->x);
  });
}

Image8 read_png8(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot read image: " + std::strerror(errno));
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  return decode_png8(bytes, path);
}

Image read_float_image(const std::string& path) {
  int width = 0, height = 0;
  std::vector<float> rgb;
  const std::string why = float_image_module(path).read(path, width, height, rgb);
  if (!why.empty()) throw InputError(path + ": " + why);
  Image out(width, height);
  for (std::size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = vec3(rgb[3 * i], rgb[3 * i + 1], rgb[3 * i + 2]);
  return out;
}

Image read_linear_image(const std::string& path) {
  const std::string ext = lowercase_extension(path);
  if (ext == ".exr") return read_float_image(path);
  if (ext == ".png") return from_srgb8(read_png8(path));
  throw InputError(path + ": cannot read '" + ext + "' images here (use .exr, linear, or .png, sRGB)");
}

}  // namespace pbgi
