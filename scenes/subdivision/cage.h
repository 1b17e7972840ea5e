// A subdivision-surface control cage as read from a file: the control points, the faces, and
// OpenSubdiv's tags (creases, corners, holes, boundary interpolation, crease method). It is plain
// data: scenes/subdivision/subdivision_surface.h turns it into OpenSubdiv's topology, and
// scenes/subdivision/obj_cage.h reads it from OBJ files with OpenSubdiv's tag lines.
//
// Conventions:
//  - Indices are 0-based (the OBJ reader converts). Face f has face_sizes[f] vertices starting
//    at face_vertices[face_offsets(f)]; faces are wound counter-clockwise seen from outside
//    (OpenSubdiv's right-handed default), as OBJ files are.
//  - Sharpness is OpenSubdiv's (Sdc::Crease): 0 smooth, >= 10 infinitely sharp; in between a
//    semi-sharp feature that stays sharp for about that many refinements.
//  - Positions are in the file's units, kept in double: OpenSubdiv refines and evaluates in
//    double, and the renderer converts to float only at the end.
//  - `face_lines` remembers the line that defined each face (and `tag_lines` each tag), so
//    problems found after parsing (a non-manifold edge, a crease on no edge) still name the line.
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace pbgi::scenes::subdivision {

enum class Scheme { CatmullClark, Loop, Bilinear };

// "catmark"/"catmull-clark", "loop", "bilinear" (OpenSubdiv's names); false for anything else.
bool parse_scheme(const std::string& name, Scheme& out);
const char* scheme_name(Scheme scheme);

// OpenSubdiv's Sdc::Options::VtxBoundaryInterpolation; the OBJ tag `t interpolateboundary`
// numbers them RenderMan's way: 0 none, 1 edge and corner, 2 edge only.
enum class BoundaryInterpolation { None, EdgeOnly, EdgeAndCorner };
// Sdc::Options::CreasingMethod: `t creasemethod 0/0/1 normal|chaikin`.
enum class CreaseMethod { Uniform, Chaikin };
// Sdc::Options::TriangleSubdivision (Catmull-Clark only): `t smoothtriangles 0/0/1 catmark|smooth`.
enum class TriangleSubdivision { CatmullClark, Smooth };

struct Crease {
  int v0 = 0, v1 = 0;  // the two ends of one cage edge
  float sharpness = 0.0f;
  int line = 0;        // where it was tagged, for messages
};

struct Corner {
  int vertex = 0;
  float sharpness = 0.0f;
  int line = 0;
};

struct Hole {
  int face = 0;
  int line = 0;
};

struct Cage {
  std::string source;  // the file, for messages
  Scheme scheme = Scheme::CatmullClark;
  BoundaryInterpolation boundary = BoundaryInterpolation::EdgeOnly;  // OpenSubdiv's regression default
  CreaseMethod crease_method = CreaseMethod::Uniform;
  TriangleSubdivision triangles = TriangleSubdivision::CatmullClark;

  std::vector<dvec3> positions;
  std::vector<int> face_sizes;
  std::vector<int> face_vertices;
  std::vector<int> face_lines;  // per face
  std::vector<Crease> creases;
  std::vector<Corner> corners;
  std::vector<Hole> holes;

  int face_count() const { return static_cast<int>(face_sizes.size()); }
  // Where each face's vertices start in face_vertices (face_count() + 1 entries).
  std::vector<int> face_offsets() const;
};

// Sdc::Crease::SHARPNESS_INFINITE: features at least this sharp never smooth out.
inline constexpr float kInfiniteSharpness = 10.0f;

}  // namespace pbgi::scenes::subdivision
