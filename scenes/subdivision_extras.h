// Subdivision surfaces in glTF scenes, marked in a mesh's `extras` (issue 6):
//
//     "meshes": [{"primitives": [...], "extras": {"pbgi_subdivision": {"scheme": "loop", "level": 2}}}]
//
//  - Every triangle primitive of the mesh is then a subdivision cage: the cage is the triangle
//    mesh itself, its vertices welded by exact position (glTF splits vertices at uv seams and
//    hard normals; the cage must not), each triangle one cage face. "loop" is the natural scheme
//    for triangles; "catmark" takes the triangles as Catmull-Clark faces (each becomes three
//    quads), "bilinear" keeps them flat. There is no quad rebuilding from triangle pairs.
//  - "level": 0..6, the uniform tessellation: every cage edge is cut into 2^level segments.
//  - Both keys are optional ("loop", 2), but the object must name one: tinygltf drops an empty
//    object from extras, so {"pbgi_subdivision": {}} marks nothing. Any other key, a scheme not listed, a level that is not
//    an integer in range, or a pbgi_subdivision that is not an object is an InputError naming
//    the file and the mesh.
//  - The primitive keeps its material (factors only: the tessellation carries no texture
//    coordinates or vertex colours) and group; GI is solved on the cage's faces (slide 18).
// scenes/subdivision/gltf_subdivision.h does the work per posed frame, with a cached topology.
#pragma once

#include <optional>
#include <string>

namespace tinygltf {
class Value;
}

namespace pbgi::scenes {

struct SubdivisionMark {
  std::string scheme = "loop";  // catmark, loop or bilinear (OpenSubdiv's names)
  int level = 2;                // every cage edge cut into 2^level segments
};

inline constexpr int kMaxSubdivisionMarkLevel = 6;

// The mark in a mesh's extras, if any; `where` names the mesh in messages ("file: meshes[3]").
std::optional<SubdivisionMark> read_subdivision_mark(const tinygltf::Value& extras, const std::string& where);

}  // namespace pbgi::scenes
