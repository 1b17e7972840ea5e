// The glTF material extras that choose how pbgi computes a material's GI (docs/gltf.md
// lists every extra; docs/proxies-and-per-pixel-gi.md explains these):
//   "extras": {"pbgi_per_pixel": true}      irradiance gathered at every pixel from the sample
//                                            cloud (Bunnell 2010, slide 19) instead of
//                                            interpolated from the vertices; default false;
//   "extras": {"pbgi_per_pixel_source": true}
//                                            the samples of meshes with this material are the
//                                            ones per-pixel GI gathers from (slide 19: "the
//                                            samples the artist marks as important"); when no
//                                            material is marked, per-pixel GI gathers from all
//                                            samples; default false;
//   "extras": {"pbgi_proxy_ratio": 0.25}     with proxy meshes on (--proxy-ratio), meshes with
//                                            this material keep about this fraction of their
//                                            triangles in their proxy; a number in (0, 1].
// and the glTF mesh primitive extras that give a primitive an artist-made proxy mesh (Bunnell
// 2010, slide 36; gi/proxy_placement.h):
//   "extras": {"pbgi_proxy_mesh": 3}         proxy meshes on (the program's ratio 1 unless
//                                            --proxy-ratio says otherwise), and GI of this
//                                            primitive is solved at the vertices of mesh 3 of the
//                                            same file (all its triangle primitives, posed by the
//                                            render primitive's node: its transform, its skin
//                                            when the proxy has JOINTS_0/WEIGHTS_0, its morph
//                                            weights when the proxy has as many targets) and
//                                            up-sampled onto this primitive. A mesh named as a
//                                            proxy is never drawn.
// Anything else under those names (a string, a ratio of 0 or above 1, a proxy index that is not
// a mesh, the primitive's own mesh, a mesh with no triangles or that has a proxy itself) is an
// InputError naming the file, the element and the property.
#pragma once

#include <string>

#include <tiny_gltf.h>

#include "scenes/scene.h"

namespace pbgi::scenes {

// Sets material.per_pixel_gi and material.proxy_ratio from `source`'s extras.
void read_pbgi_extras(const tinygltf::Material& source, Material& material, const std::string& where);

// A primitive's extras.pbgi_proxy_mesh of mesh `own_mesh`: the proxy's mesh index, or -1 when
// absent. Checks the index names another mesh of the file's `mesh_count`.
int read_proxy_mesh(const tinygltf::Value& primitive_extras, std::size_t own_mesh, std::size_t mesh_count,
                    const std::string& where);

}  // namespace pbgi::scenes
