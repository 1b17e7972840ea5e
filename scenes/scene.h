// Public API (docs/library.md): Scene, Camera, SceneSelection, framing_camera.
//
// A scene as the renderer consumes it: triangle primitives already in world space, their
// materials, and at most one camera. Loaders (scenes/gltf_loader.h) flatten the glTF node
// hierarchy into this form.
//
// Conventions: world space is glTF's (right-handed, +y up, metres). Triangles are wound
// counter-clockwise seen from their front. Normals and tangents are unit length; tangent.w is
// the bitangent sign (bitangent = cross(normal, tangent.xyz) * tangent.w), as in glTF.
// Colours are linear RGB; emission is radiance (the glTF emissive factor times
// KHR_materials_emissive_strength).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/math.h"
#include "scenes/cage_gi.h"
#include "scenes/subdivision_extras.h"
#include "scenes/texture.h"
#include "scenes/texture_transform.h"

namespace pbgi::scenes {

// A texture as a material uses it (glTF textureInfo): which texture, which uv set, the
// KHR_texture_transform. texture == -1: none.
struct TextureRef {
  int texture = -1;  // index into Scene::textures
  int tex_coord = 0;
  TextureTransform transform;
  int uv_set() const { return transform.uv_set(tex_coord); }
};

struct Texture {
  std::string name;
  std::shared_ptr<const TextureImage> image;  // shared: posing a scene per frame copies no texels
  Sampler sampler;
};

// A translucent material's medium, for the dipole diffusion profile (Jensen et al. 2001,
// gi/dipole.h). Coefficients per colour channel, in 1 / scene unit. See
// docs/subsurface.md for how glTF sets them.
struct Subsurface {
  vec3 sigma_a{0.0f};        // absorption coefficient
  vec3 sigma_s_prime{1.0f};  // reduced scattering coefficient (1 - g) sigma_s
  float eta = 1.3f;          // relative index of refraction, medium over outside
};

struct Material {
  enum class AlphaMode { Opaque, Mask, Blend };
  std::string name;
  vec3 base_colour{1.0f};  // glTF baseColorFactor (rgb)
  float metallic = 1.0f;   // glTF defaults
  float roughness = 1.0f;
  vec3 emission{0.0f};     // radiance
  bool double_sided = false;
  TextureRef base_colour_texture;  // sRGB, multiplies base_colour
  TextureRef emissive_texture;     // sRGB, multiplies emission
  TextureRef metallic_roughness_texture;  // linear: B multiplies metallic, G roughness
  TextureRef normal_texture;              // linear tangent-space normal, xy scaled by normal_scale
  float normal_scale = 1.0f;
  TextureRef occlusion_texture;           // linear R: baked occlusion (slide 35)
  float occlusion_strength = 1.0f;
  // glTF alphaMode: MASK discards fragments with alpha < alpha_cutoff; BLEND is rendered as MASK
  // with cutoff 0.5 (PBGI samples are opaque disks; see docs/gltf.md).
  AlphaMode alpha_mode = AlphaMode::Opaque;
  float alpha_cutoff = 0.5f;
  float base_alpha = 1.0f;  // baseColorFactor's alpha
  std::optional<Subsurface> subsurface;  // set: translucent (gi/subsurface.h)
  // extras.pbgi_per_pixel (scenes/pbgi_extras.h): irradiance gathered at every pixel from the
  // sample cloud instead of interpolated from the vertices (slide 19).
  bool per_pixel_gi = false;
  // extras.pbgi_per_pixel_source: per-pixel pixels gather only from the samples of materials so
  // marked (and the punctual lights), when any material is (shading/per_pixel_gi.h).
  bool per_pixel_source = false;
  // extras.pbgi_proxy_ratio in (0, 1]: the proxy ratio of meshes with this material when proxy
  // meshes are on (gi/proxy_placement.h); 0: the --proxy-ratio.
  float proxy_ratio = 0.0f;
};

// A material from its factors alone (no textures), for code and tests that build scenes.
inline Material plain_material(std::string name, vec3 base_colour, float metallic, float roughness,
                               vec3 emission = vec3(0.0f)) {
  Material m;
  m.name = std::move(name);
  m.base_colour = base_colour;
  m.metallic = metallic;
  m.roughness = roughness;
  m.emission = emission;
  return m;
}

struct Primitive {
  std::string name;  // where it came from, for messages: "meshes[3].primitives[0]"
  std::vector<vec3> positions;
  std::vector<vec3> normals;
  std::vector<vec4> tangents;
  std::vector<std::vector<vec2>> uvs;  // TEXCOORD_0, TEXCOORD_1, ... (each vertex-count long)
  std::vector<vec4> colours;           // COLOR_0 as linear RGBA, or empty (white)
  std::vector<std::uint32_t> indices;  // three per triangle
  std::uint32_t material = 0;          // index into Scene::materials
  std::uint32_t group = 0;             // index into Scene::group_names (scenes/group_extras.h)
  // Set: the primitive may move from frame to frame (the chosen animation targets its node or
  // an ancestor, or a joint of its skin). A hint for the solver (gi::Sample::moves).
  bool animated = false;
  // Set: a tessellated subdivision surface whose GI is solved on its cage's faces and carried
  // to these vertices (slide 18, scenes/cage_gi.h); shared, so posing copies no maps.
  std::shared_ptr<const CageGi> cage_gi;
  // Set: a glTF subdivision cage (mesh extras pbgi_subdivision) still to be tessellated by
  // scenes/subdivision/gltf_subdivision.h.
  std::optional<SubdivisionMark> subdivision;
  // Set: an artist's proxy mesh (glTF primitive extras pbgi_proxy_mesh, scenes/pbgi_extras.h),
  // posed like this primitive, whose vertices carry its GI in proxy mode (gi/proxy_placement.h).
  std::shared_ptr<const Primitive> artist_proxy;
};

struct Camera {
  enum class Type { Perspective, Orthographic };
  Type type = Type::Perspective;
  std::string name;
  float yfov = 0.6860f;     // radians (perspective)
  float xmag = 1, ymag = 1;  // half extents (orthographic)
  float znear = 0.01f;
  float zfar = 0.0f;        // 0: infinite (perspective only)
  mat4 camera_to_world{1.0f};  // rigid: looks along its local -z with +y up
};

// A KHR_lights_punctual light placed in world space. Photometric units are taken as radiometric
// ones of the scene (1 candela = 1 unit of radiant intensity, 1 lux = 1 unit of irradiance),
// so emissive materials and punctual lights share one scale; --exposure adjusts the image.
struct Light {
  enum class Type { Point, Spot, Directional };
  Type type = Type::Point;
  std::string name;
  vec3 colour{1.0f};
  float intensity = 1.0f;   // candela (point, spot) or lux (directional)
  float range = 0.0f;       // 0: infinite (not used by the solver yet)
  float inner_cone = 0.0f;  // radians (spot)
  float outer_cone = 0.7853981634f;
  vec3 position{0.0f};
  vec3 direction{0, 0, -1};  // unit, the direction light travels (the node's -z)
  std::uint32_t group = 0;   // its node's group, index into Scene::group_names
  bool animated = false;     // the chosen animation targets its node or an ancestor
};

struct Bounds {
  vec3 lo{0.0f}, hi{0.0f};
  bool empty = true;
  void extend(const vec3& p);
};

struct Scene {
  std::string source;  // the file it came from, for messages
  std::vector<Primitive> primitives;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::optional<Camera> camera;
  std::vector<Light> lights;
  // Group dependencies (Bunnell 2010, slides 33-34; scenes/group_extras.h). group_names[0] is
  // "default" (empty: one group). group_weights[receiver * groups + emitter] in [0, 1] is how
  // much a receiver group gathers from an emitter group, evaluated at the posed time; empty
  // when every weight is 1.
  std::vector<std::string> group_names;
  std::vector<float> group_weights;
  // What the lights that are sized and placed by the scene's extent (gi/light_samples.h's
  // point, spot and directional lights, scenes/area_light.h) measure instead of bounds(): set by
  // instantiate for a scene its animation moves, to the bounds of the same scene at time 0, so
  // that those lights stay where they are while the scene animates (and a still and the same
  // frame of a sequence see the same lights). Unset: bounds().
  std::optional<Bounds> reference_bounds;

  Bounds bounds() const;
  // reference_bounds if set, else bounds()
  Bounds light_bounds() const { return reference_bounds ? *reference_bounds : bounds(); }
  std::size_t triangle_count() const;
};

// What to take from a file that holds several scenes, cameras or animations. Each selector is
// empty (the file's default scene, its first camera, its first animation), a decimal index, or a
// name; animation "none" renders the rest pose. `time` is in seconds.
struct SceneSelection {
  std::string scene;
  std::string camera;
  std::string animation;
  float time = 0.0f;
};

// A camera that frames `bounds` from the +z side looking along -z, with the default scene's
// field of view; used when a file has no camera.
Camera framing_camera(const Bounds& bounds, float aspect);

}  // namespace pbgi::scenes
