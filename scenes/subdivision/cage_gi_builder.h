// The GI side of a tessellated cage (slide 18, scenes/cage_gi.h): one sample per cage face and
// the maps that carry values solved on them to the tessellated vertices.
//
// Per face with a limit surface (holes get none):
//  - position, normal, tangent: the limit surface at Bfr's centre coordinate of the face (the
//    parametric centre of a quad, the centroid of a triangle, the shared corner of an n-gon's
//    sub-faces), normal = normalize(dP/du x dP/dv), tangent = normalize(dP/du), as the
//    tessellation's (scenes/subdivision/limit_tessellation.h);
//  - area: the face's limit-surface area, as the area of a fixed 4-per-edge Bfr tessellation of
//    the face (independent of the render tessellation's rates and so of the camera; within a few
//    per cent of the true limit area on the shapes tested).
// Cage vertices take the area-weighted mean of their faces' samples; tessellated vertices the
// limit stencil of the cage vertices (TessellatedMesh::stencils).
#pragma once

#include "scenes/cage_gi.h"
#include "scenes/subdivision/limit_tessellation.h"

namespace pbgi::scenes::subdivision {

// `mesh` must be a tessellation of `surface` (its stencils index the cage's vertices).
CageGi build_cage_gi(const SubdivisionSurface& surface, const TessellatedMesh& mesh);

// The per-face samples alone (the first part of build_cage_gi), at the cage's current positions.
std::vector<CageGi::Sample> cage_face_samples(const SubdivisionSurface& surface);

}  // namespace pbgi::scenes::subdivision
