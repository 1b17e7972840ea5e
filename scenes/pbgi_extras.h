// The glTF material extras that choose how pbgi computes a material's GI (README "Proxy meshes
// and per-pixel GI"):
//   "extras": {"pbgi_per_pixel": true}      irradiance gathered at every pixel from the sample
//                                            cloud (Bunnell 2010, slide 19) instead of
//                                            interpolated from the vertices; default false;
//   "extras": {"pbgi_proxy_ratio": 0.25}     with proxy meshes on (--proxy-ratio), meshes with
//                                            this material keep about this fraction of their
//                                            triangles in their proxy; a number in (0, 1].
// Anything else under those names (a string, a ratio of 0 or above 1) is an InputError naming
// the file, the material and the property.
#pragma once

#include <string>

#include <tiny_gltf.h>

#include "scenes/scene.h"

namespace pbgi::scenes {

// Sets material.per_pixel_gi and material.proxy_ratio from `source`'s extras.
void read_pbgi_extras(const tinygltf::Material& source, Material& material, const std::string& where);

}  // namespace pbgi::scenes
