// The interface between core/image_io.cpp and pbgi_float_image_module, the shared module that
// reads and writes float images (EXR) through OpenImageIO. image_io.cpp loads it with dlopen
// the first time a float image is read or written, so a process that only writes PNGs never maps
// OpenImageIO and the ~260 libraries Debian's build of it pulls in (OpenCV, ffmpeg, GDAL...).
// Both sides are built together by this project: C++ types cross the boundary.
#pragma once

#include <string>
#include <vector>

namespace pbgi {

struct FloatImageModule {
  // Writes `width` x `height` linear RGB floats to `path`, the format chosen by its extension
  // (EXR: zip-compressed, lossless). Returns "" on success, else why it failed.
  std::string (*write)(const std::string& path, int width, int height, const float* rgb);
  // Reads any image OpenImageIO knows as linear float RGB. Returns "" on success, else why not.
  std::string (*read)(const std::string& path, int& width, int& height, std::vector<float>& rgb);
};

}  // namespace pbgi

// What the module exports; dlsym looks this name up.
extern "C" const pbgi::FloatImageModule* pbgi_float_image_module();
inline constexpr const char* kFloatImageModuleSymbol = "pbgi_float_image_module";

// The module's file: defined by core/float_image_module_path.cpp in each program that links
// pbgi_image_io (the build tree's module, or the installed one).
extern "C" const char* pbgi_float_image_module_path();
