// A subdivision cage as a scene the renderer draws, the way `pbgi cage.obj` renders it: the limit
// surface tessellated (adaptively for the image by default) into one scenes::Primitive with a
// plain material, lit by an area light (cage_area_light) and seen by a camera framing the cage
// (cage_framing_camera). The camera frames the cage's bounds, which contain the limit
// surface (it lies inside the cage's hull), so it is known before tessellating and the adaptive
// rates are those of the camera that renders.
// GI is solved on the cage, one sample per face, and carried to the tessellated vertices (slide
// 18; scenes/subdivision/cage_gi_builder.h); gi_on_cage = false solves at the tessellated
// vertices instead (the renderer's usual placement), for comparison.
#pragma once

#include <optional>
#include <string>

#include "scenes/gltf_asset.h"
#include "scenes/scene.h"
#include "scenes/subdivision/edge_rates.h"
#include "scenes/subdivision/limit_tessellation.h"

namespace pbgi::scenes::subdivision {

struct CageSceneOptions {
  std::optional<Scheme> scheme;  // overrides the file's (scenes/subdivision/obj_cage.h)
  int uniform_rate = 0;          // > 0: every cage edge cut into this many segments; 0: adaptive
  AdaptiveRateOptions adaptive;
  bool gi_on_cage = true;
  // OBJ has no culling flag and OBJ viewers draw both sides: the cage's surface receives, emits
  // and is seen from both sides unless single_sided (--single-sided).
  bool single_sided = false;
};

// The cage's surface: base colour 0.8 grey, dielectric, roughness 0.5 (a clay-like look; glTF's
// default material is a rough metal, which PBGI renders dark); double-sided unless `single_sided`.
Material cage_material(bool single_sided = false);

Bounds cage_bounds(const Cage& cage);

// A three-quarter view of `bounds`: from the +y side, above and a little to the right
// (direction (0.45, 1, 0.55) from the centre), with +z up on screen, far enough for the bounds'
// sphere to fit the field of view (scenes::framing_camera's). OpenSubdiv's shapes are modelled
// with +z up (the pawn stands on z = 0), unlike glTF's +y, and from there the default light
// (travelling along (-0.3, -0.8, -0.5)) comes from in front of the camera and above.
Camera cage_framing_camera(const Bounds& bounds, float aspect);

Primitive to_primitive(const TessellatedMesh& mesh, std::string name, std::uint32_t material);

// The cage scenes' light: a square emitter of side r (r = half the bounds' diagonal), its centre
// r * (-1, 0.6, 1.2) from the bounds' centre (above, left of and behind the cage as the framing
// camera sees it, outside its view), facing the centre; emitted radiance 6, black, single-sided.
// Returns the primitive and appends its material to `materials`.
Primitive cage_area_light(const Bounds& bounds, std::vector<Material>& materials);

struct CageShot {
  Scene scene;
  Camera camera;
};

// Reads the OBJ cage at `path` and tessellates it for an image of `height` pixels at `aspect`,
// once its size at those rates has passed the memory budget (core/memory_budget.h).
// `pool` (may be null) tessellates the faces in parallel; the result is the same.
CageShot cage_shot(const std::string& path, float aspect, int height, const CageSceneOptions& options,
                   const WarningFn& warn, ThreadPool* pool = nullptr);

}  // namespace pbgi::scenes::subdivision
