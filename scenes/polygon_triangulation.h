// Triangles of one planar-ish polygon (an OBJ n-gon, scenes/obj_scene.h), by ear clipping in the
// plane of its Newell normal (Eberly, "Triangulation by Ear Clipping", 2002).
//
// Conventions: the triangles keep the polygon's winding (each is three of its corners in the
// polygon's order), so a face's front stays its front. A convex polygon is a fan from corner 0.
// A concave one is clipped ear by ear: a corner is an ear when it turns the polygon's way and no
// other remaining corner lies inside or on its triangle; the first ear in the polygon's order is
// cut, so the result is a function of the corners alone. A polygon with no ear left (it crosses
// itself, or is degenerate) has its rest fanned from its first remaining corner. Triangles of
// zero area (collinear corners) are left out.
// Unlike tinyobjloader's own triangulation (2.0.0rc10), which decides convexity by the sign of
// a triangle made with the origin and so cuts concave polygons wrongly where they lie.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

// Corner indices (into `corners`), three per triangle.
std::vector<std::uint32_t> triangulate_polygon(std::span<const vec3> corners);

}  // namespace pbgi::scenes
