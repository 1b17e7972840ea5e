// Where core/image_io.cpp finds the float image module (core/float_image_module.h). Compiled
// into every target that links pbgi_image_io, not into the library (core/CMakeLists.txt): with
// PBGI_FLOAT_IMAGE_MODULE naming the module in the build tree for this build's programs and
// tests, and the installed module for a program built against the installed package. A path
// compiled into the static library would name the build tree wherever the library is installed.
#include "core/float_image_module.h"

extern "C" const char* pbgi_float_image_module_path() { return PBGI_FLOAT_IMAGE_MODULE; }
