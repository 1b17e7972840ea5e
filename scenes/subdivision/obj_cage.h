// Reading subdivision control cages from OBJ files with OpenSubdiv's tag lines, as in
// OpenSubdiv's regression shapes (regression/shapes/*.h, tests/assets/opensubdiv/shapes).
//
// Lines read (everything else -- vt, vn, g, o, s, usemtl, mtllib, l, comments -- is ignored):
//   v x y z [w]                 a control point (w ignored)
//   f a b c ...                 a face; each item is v, v/vt, v//vn or v/vt/vn; OBJ's 1-based
//                               indices, negative ones counting back from the last vertex
//   t NAME I/F/S ints floats strings    a tag, I integers, F floats and S strings:
//     t crease I/1/0 v0 v1 ... s    the edges of the vertex chain v0-v1-... get sharpness s
//                                   (RenderMan's chain; OpenSubdiv's files use pairs, the same)
//     t corner I/F/0 v... s...      vertex sharpness, one value for all or one per vertex
//     t hole I/0/0 f...             faces removed from the surface (their cage stays topology)
//     t interpolateboundary 1/0/0 n 0 none, 1 edge and corner, 2 edge only (the default)
//     t creasemethod 0/0/1 normal|chaikin
//     t smoothtriangles 0/0/1 catmark|smooth
//     t scheme 0/0/1 catmark|loop|bilinear     (pbgi's own: the scheme inside the file)
//   Tag indices are 0-based, as in OpenSubdiv. Other tag names (facevaryinginterpolateboundary,
//   ...) are a warning and ignored.
// The scheme is, first match wins: the caller's override (the program's --subdiv-scheme), a
// `t scheme` line, the file name's prefix as OpenSubdiv's shapes are named (catmark_, loop_,
// bilinear_), else Catmull-Clark.
//
// Errors are InputError "file:line: problem", for syntax (a malformed number, a tag whose
// counts do not match its arguments) and, through scenes/subdivision/cage_validation.h, for
// topology (bad indices, faces with fewer than 3 vertices, non-manifold edges, tags out of range).
#pragma once

#include <optional>
#include <string>

#include "scenes/gltf_asset.h"
#include "scenes/subdivision/cage.h"

namespace pbgi::scenes::subdivision {

bool is_obj_path(const std::string& path);  // ends in .obj, any case

Cage read_obj_cage_file(const std::string& path, const WarningFn& warn, std::optional<Scheme> scheme = {});
// `name` stands for the file in messages and gives the scheme prefix.
Cage parse_obj_cage(const std::string& text, const std::string& name, const WarningFn& warn,
                    std::optional<Scheme> scheme = {});

}  // namespace pbgi::scenes::subdivision
