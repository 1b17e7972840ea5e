// Polygon OBJ files with their MTL materials as a Scene (docs/obj.md): faces of any size
// (scenes/polygon_triangulation.h), groups, smoothing groups, negative indices, Kd / map_Kd /
// Ks / Ns / Ke / d / map_d (scenes/mtl_material.h). Subdivision cages are OBJ files too; which
// reader a file goes to is scenes/subdivision/obj_kind.h's choice.
//
// Conventions:
//  - Structure (g, o, s, usemtl, mtllib, faces) is read by tinyobjloader; every number and index
//    first by pbgi's strict pass (scenes/obj_scan.h), whose values are the ones used.
//  - One Primitive per group (tinyobjloader's shape) and material, in the file's order, named
//    "group NAME, material NAME".
//  - Normals: a face corner's `vn` is used as given (normalised). Without one, the corner's
//    normal is the face's (Newell's normal of the polygon) when the face's smoothing group is 0
//    (`s off`), else the area-weighted mean of the normals of the faces of its smoothing group
//    around that vertex. Faces wound inconsistently still smooth: a face wound against its
//    neighbour across a shared edge joins the mean turned around.
//  - Winding: a face's front is the side its corners turn counter-clockwise around, unless all
//    its corners have `vn` and they point the other way, then the face is turned to face them.
//    Computed normals are turned to the face's front. All materials are double-sided
//    (Material::double_sided: they receive, emit and are seen from both sides) unless
//    single_sided.
//  - uv: OBJ's `vt` has its origin at the image's bottom-left; v is flipped to glTF's top-left.
//  - Materials: scene.materials is the .mtl files' materials in order, then the default one
//    (default_obj_material) for faces without one. A .mtl that cannot be found is one warning
//    naming it; its faces get the default material. A texture that cannot be read or decoded
//    is an error.
//  - No camera: the program frames the scene's bounds (scenes::framing_camera), as for glTF.
// Errors are InputError "file:line: problem" (or "file: problem").
#pragma once

#include <string>

#include "scenes/gltf_asset.h"
#include "scenes/scene.h"

namespace pbgi::scenes {

struct ObjSceneOptions {
  bool single_sided = false;  // --single-sided
};

Scene load_obj_scene(const std::string& path, const ObjSceneOptions& options, const WarningFn& warn);
// `name` stands for the file in messages; .mtl files are looked up in `folder`.
Scene parse_obj_scene(const std::string& text, const std::string& name, const std::string& folder,
                      const ObjSceneOptions& options, const WarningFn& warn);

}  // namespace pbgi::scenes
