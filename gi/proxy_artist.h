// Artist-made proxy meshes (Bunnell 2010, slide 36: "proxy meshes can be made by hand"): a render
// primitive's scenes::Primitive::artist_proxy (glTF primitive extras pbgi_proxy_mesh,
// scenes/pbgi_extras.h) carries its GI in proxy mode instead of a decimation (gi/proxy_mesh.h).
//
// Conventions:
//  - The proxy's vertices are its own (not render vertices): proxy vertex j is the artist mesh's
//    vertex j, posed like the render primitive; ProxyMesh::vertices is then the identity.
//  - A proxy sample takes its position and frame from the artist mesh, its area from the artist
//    mesh's triangles (gi/proxy_mesh.h), and its reflectance, emission and shadow from the render
//    surface: interpolated, with the barycentrics of the closest point, from the render samples of
//    the render triangle nearest to the proxy vertex (the up-sampling search run the other way,
//    gi/proxy_upsampling.h). So the proxy needs no material of its own; its glTF material is not
//    read.
//  - Render vertices up-sample from the proxy as from a decimated one. Both searches are
//    topological, cached with the render and proxy topologies (gi/proxy_placement.h), valid while
//    both deform.
#pragma once

#include <vector>

#include "core/thread_pool.h"
#include "gi/proxy_mesh.h"
#include "gi/proxy_upsampling.h"
#include "gi/sample.h"
#include "scenes/scene.h"

namespace pbgi::gi {

// The artist mesh as a ProxyMesh over its own vertices.
ProxyMesh artist_proxy_mesh(const scenes::Primitive& artist);

// For each artist vertex, the nearest render triangle and the barycentrics on it.
Upsampling artist_attribute_map(const scenes::Primitive& render, const scenes::Primitive& artist, ThreadPool& pool);

// The proxy's front samples; render_samples[v] is render vertex v's sample.
std::vector<Sample> artist_proxy_samples(const scenes::Primitive& render, const scenes::Primitive& artist,
                                         const Upsampling& attributes, const Sample* render_samples);

}  // namespace pbgi::gi
