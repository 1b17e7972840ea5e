// Tangent frames for surfaces that come without tangents.
//
// The frame only has to be consistent between a sample and the surface it lights (the three
// irradiance values live in it), so any smooth, deterministic choice works until normal maps
// need MikkTSpace tangents (issue 4). The frame from a normal alone is Duff et al. 2017,
// "Building an Orthonormal Basis, Revisited" (JCGT 6(1)): branch only on the sign of n.z.
#pragma once

#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

// A unit tangent perpendicular to n, built from n alone.
vec3 tangent_from_normal(const vec3& n);
// t made perpendicular to n and unit length (Gram-Schmidt); falls back to tangent_from_normal
// when t is (nearly) parallel to n or zero.
vec3 orthonormal_tangent(const vec3& n, const vec3& t);
// tangent_from_normal for every normal, with bitangent sign +1.
std::vector<vec4> tangents_from_normals(const std::vector<vec3>& normals);

}  // namespace pbgi::scenes
