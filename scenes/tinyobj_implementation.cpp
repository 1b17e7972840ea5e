// tinyobjloader's implementation, compiled here from Debian's header (libtinyobjloader-dev)
// rather than linked from its shared library: under the project's floating-point flags
// (-ffp-contract=off), and, in the fuzzing build, with the sanitizers and coverage of the rest
// (docs/dependencies.md). Only scenes/obj_scene.cpp calls it.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
