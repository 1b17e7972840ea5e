// MikkTSpace-compatible tangents for meshes that come without them.
// Source: Mikkelsen 2008, "Simulation of Wrinkled Surfaces Revisited" (MSc thesis), and the
// reference implementation mikktspace.c (genTangSpaceDefault: angular threshold 180 degrees),
// which glTF 2.0 names: "When tangents are not specified, client implementations SHOULD
// calculate tangents using default MikkTSpace algorithms".
//
// Conventions:
//  - Input: an indexed triangle list (three indices per triangle, counter-clockwise), unit
//    normals, glTF uvs (origin top-left, v down).
//  - Output tangent: xyz unit and perpendicular to the vertex normal, along increasing u;
//    w = +1 or -1 with bitangent = cross(normal, tangent.xyz) * w pointing along DEcreasing v,
//    i.e. up the image: glTF's normal-texture convention (+Y is up in the image). This is
//    MikkTSpace run on glTF's v-down uvs with the sign negated (as three.js'
//    computeMikkTSpaceTangents(negateSign = true) and Blender's exporter, which runs MikkTSpace
//    in its v-up uv space); the tangent directions are MikkTSpace's exactly. A non-mirrored
//    mapping (the image appears unmirrored on the front face) gives w = +1, a mirrored one -1.
//
// Where this follows mikktspace.c step by step (in float, as it does):
//  1. Vertices are welded by value: equal position, normal and uv (float ==) are one vertex.
//  2. Triangles with two equal corner positions are degenerate; they take, per corner, the
//     result of the first non-degenerate corner with the same welded vertex.
//  3. Per triangle: the first-order tangent vOs = dP/du and vOt = dP/dv from the uv
//     derivatives (its eq. 18, 19), normalised, signed by the uv area's orientation; a triangle
//     with zero uv area or a zero derivative is "group with any".
//  4. Neighbours across shared edges of opposite direction (manifold pairing, sorted edges).
//  5. For each vertex, corners are grouped by walking the triangle fan across shared edges,
//     only through triangles of the same orientation ("group with any" triangles join the first
//     group that reaches them and take its orientation). Mirrored uvs therefore split a vertex.
//  6. Within a group, corners whose projected tangents are not exactly opposite (the 180-degree
//     threshold) form a sub-group; its tangent is the sum over its triangles, in ascending
//     order, of the tangent projected onto the vertex normal times the corner angle (acos from
//     detmath), normalised.
// Where it differs: a corner MikkTSpace leaves at its default (1, 0, 0) -- a triangle whose uvs
// are all degenerate and that no group reached, or a degenerate triangle whose vertices no good
// triangle uses -- gets instead the deterministic frame of tangent_from_normal
// (scenes/tangent_frame.h) with w = +1, perpendicular to the normal. So does a corner whose
// accumulated tangent is zero. Non-manifold edges pair in sorted order as MikkTSpace does, but
// quads (MikkTSpace's 4-vertex faces) are not a concept here: input is triangles only.
// Magnitudes (MikkTSpace's fMagS/fMagT) and the bitangent vector are not computed.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes {

// One tangent per index (per triangle corner), MikkTSpace's native result. Corners that share
// a vertex can differ (mirrored uvs, or fans that do not connect across edges).
// Contract: the three attribute arrays have one entry per vertex; indices.size() % 3 == 0;
// every index < positions.size().
std::vector<vec4> generate_corner_tangents(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                           const std::vector<vec2>& uvs, const std::vector<std::uint32_t>& indices);

// One tangent per vertex: the tangent of the first corner (in index order) that uses the
// vertex; vertices no triangle uses get tangent_from_normal with w = +1. Exact MikkTSpace where
// all corners of a vertex agree; where they do not, use generate_corner_tangents and
// split_vertices_by_tangent.
std::vector<vec4> generate_tangents(const std::vector<vec3>& positions, const std::vector<vec3>& normals,
                                    const std::vector<vec2>& uvs, const std::vector<std::uint32_t>& indices);

// De-indexing where corner tangents disagree. Vertex v keeps its index and vertex_tangents[v]
// (generate_tangents' result: its first corner's tangent); each further distinct corner tangent
// (bitwise) of v gets a new vertex, appended in corner order, that copies v's other attributes.
struct TangentSplit {
  std::vector<std::uint32_t> indices;  // the same triangles, rewritten
  std::vector<std::uint32_t> source;   // for every vertex of the result, the input vertex it copies
  std::vector<vec4> tangents;          // for every vertex of the result
};
TangentSplit split_vertices_by_tangent(const std::vector<std::uint32_t>& indices,
                                       const std::vector<vec4>& corner_tangents,
                                       const std::vector<vec4>& vertex_tangents);

}  // namespace pbgi::scenes
