// Reading a glTF file into a GltfAsset: every accessor read and checked once, here.
#include "scenes/gltf_asset.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <tuple>
#include <type_traits>

#include "core/error.h"
#include "core/input_file.h"
#include "core/memory_budget.h"
#include "scenes/gltf_accessor.h"
#include "scenes/pbgi_extras.h"
#include "scenes/subsurface_material.h"
#include "scenes/tangent_frame.h"
#include "scenes/tangent_generation.h"

namespace pbgi::scenes {
namespace {

// Extensions whose absence changes nothing this loader reads, or that it implements.
bool extension_supported(const std::string& name) {
  return name == "KHR_materials_emissive_strength" || name == "KHR_lights_punctual" ||
         name == "KHR_texture_transform" || name == "KHR_materials_diffuse_transmission" ||
         name == "KHR_materials_volume" || name == "KHR_materials_ior";  // the last three: scenes/subsurface_material.h
}

// Images are decoded by the project itself (scenes/texture.h, stb_image) as tinygltf meets them;
// a failure is kept as a message, reported as a warning, and the image left empty. An image
// over the memory budget stops the loading instead (tinygltf is told the image failed) and is
// thrown once tinygltf returns.
struct DecodedImages {
  std::vector<std::shared_ptr<const TextureImage>> images;
  std::vector<std::string> failures;
  std::uint64_t kept_bytes = 0;  // of the images decoded so far
  std::optional<std::string> over_budget;
  std::optional<std::string> bad_view;  // an image's bufferView outside its buffer: thrown too
  const tinygltf::Model* model = nullptr;  // the model tinygltf is filling
};

bool decode_image(tinygltf::Image* image, const int index, std::string*, std::string*, int, int, const unsigned char* bytes,
                  int size, void* user) {
  auto* decoded = static_cast<DecodedImages*>(user);
  if (index < 0) return true;
  if (decoded->images.size() <= static_cast<std::size_t>(index)) decoded->images.resize(index + 1);
  // tinygltf (Debian 12's) passes an image's bufferView here without checking that it lies
  // inside its buffer (it has checked both indices): stb would read past the buffer's end.
  if (image != nullptr && image->bufferView >= 0 && decoded->model != nullptr) {
    const tinygltf::BufferView& view = decoded->model->bufferViews[static_cast<std::size_t>(image->bufferView)];
    const std::size_t bytes_in_buffer = decoded->model->buffers[static_cast<std::size_t>(view.buffer)].data.size();
    if (view.byteOffset > bytes_in_buffer || view.byteLength > bytes_in_buffer - view.byteOffset) {
      decoded->bad_view = "images[" + std::to_string(index) + "]: bufferViews[" + std::to_string(image->bufferView) +
                          "] runs past the end of its buffer (" + std::to_string(bytes_in_buffer) + " bytes)";
      return false;
    }
  }
  try {
    decoded->images[index] = std::make_shared<TextureImage>(decode_texture(
        bytes, size > 0 ? static_cast<std::size_t>(size) : 0, "images[" + std::to_string(index) + "]", decoded->kept_bytes));
    decoded->kept_bytes += memory::texture_kept_bytes(static_cast<std::uint64_t>(decoded->images[index]->width),
                                                      static_cast<std::uint64_t>(decoded->images[index]->height));
  } catch (const memory::OverBudget& e) {
    decoded->over_budget = e.what();
    return false;
  } catch (const InputError& e) {
    decoded->failures.push_back(e.what());
  }
  return true;
}

TextureRef texture_ref(int index, int tex_coord, const tinygltf::ExtensionMap& extensions) {
  TextureRef ref;
  ref.texture = index;
  ref.tex_coord = std::max(tex_coord, 0);
  auto ext = extensions.find("KHR_texture_transform");
  if (index >= 0 && ext != extensions.end()) {
    const tinygltf::Value& v = ext->second;
    auto pair = [&](const char* key, vec2 fallback) {
      if (!v.Has(key) || v.Get(key).ArrayLen() != 2) return fallback;
      return vec2(static_cast<float>(v.Get(key).Get(0).GetNumberAsDouble()), static_cast<float>(v.Get(key).Get(1).GetNumberAsDouble()));
    };
    ref.transform.offset = pair("offset", vec2(0.0f));
    ref.transform.scale = pair("scale", vec2(1.0f));
    if (v.Has("rotation")) ref.transform.rotation = static_cast<float>(v.Get("rotation").GetNumberAsDouble());
    if (v.Has("texCoord")) ref.transform.tex_coord = v.Get("texCoord").GetNumberAsInt();
  }
  return ref;
}

std::string indexed(const char* what, std::size_t i) { return std::string(what) + "[" + std::to_string(i) + "]"; }

Material convert_material(const tinygltf::Material& m) {
  Material out;
  out.name = m.name;
  const auto& pbr = m.pbrMetallicRoughness;
  if (pbr.baseColorFactor.size() >= 3)
    out.base_colour = vec3(static_cast<float>(pbr.baseColorFactor[0]), static_cast<float>(pbr.baseColorFactor[1]),
                           static_cast<float>(pbr.baseColorFactor[2]));
  out.metallic = std::clamp(static_cast<float>(pbr.metallicFactor), 0.0f, 1.0f);
  out.roughness = std::clamp(static_cast<float>(pbr.roughnessFactor), 0.0f, 1.0f);
  float strength = 1.0f;
  auto ext = m.extensions.find("KHR_materials_emissive_strength");
  if (ext != m.extensions.end() && ext->second.Has("emissiveStrength"))
    strength = static_cast<float>(ext->second.Get("emissiveStrength").GetNumberAsDouble());
  if (m.emissiveFactor.size() == 3)
    out.emission = vec3(static_cast<float>(m.emissiveFactor[0]), static_cast<float>(m.emissiveFactor[1]),
                        static_cast<float>(m.emissiveFactor[2])) * std::max(strength, 0.0f);
  out.double_sided = m.doubleSided;
  if (pbr.baseColorFactor.size() == 4) out.base_alpha = static_cast<float>(pbr.baseColorFactor[3]);
  if (m.alphaMode == "MASK") out.alpha_mode = Material::AlphaMode::Mask;
  else if (m.alphaMode == "BLEND") out.alpha_mode = Material::AlphaMode::Blend;
  out.alpha_cutoff = m.alphaMode == "MASK" ? static_cast<float>(m.alphaCutoff) : 0.5f;
  out.base_colour_texture = texture_ref(pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, pbr.baseColorTexture.extensions);
  out.emissive_texture = texture_ref(m.emissiveTexture.index, m.emissiveTexture.texCoord, m.emissiveTexture.extensions);
  out.metallic_roughness_texture = texture_ref(pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord,
                                               pbr.metallicRoughnessTexture.extensions);
  out.normal_texture = texture_ref(m.normalTexture.index, m.normalTexture.texCoord, m.normalTexture.extensions);
  out.normal_scale = static_cast<float>(m.normalTexture.scale);
  out.occlusion_texture = texture_ref(m.occlusionTexture.index, m.occlusionTexture.texCoord, m.occlusionTexture.extensions);
  out.occlusion_strength = std::clamp(static_cast<float>(m.occlusionTexture.strength), 0.0f, 1.0f);
  return out;
}

NodePose rest_pose(const tinygltf::Node& node, const tinygltf::Model& model) {
  NodePose p;
  if (node.matrix.size() == 16) {
    p.has_matrix = true;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) p.matrix[c][r] = static_cast<float>(node.matrix[c * 4 + r]);
  }
  if (node.translation.size() == 3)
    p.translation = vec3(static_cast<float>(node.translation[0]), static_cast<float>(node.translation[1]),
                         static_cast<float>(node.translation[2]));
  if (node.rotation.size() == 4)
    p.rotation = glm::quat(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                           static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
  if (node.scale.size() == 3)
    p.scale = vec3(static_cast<float>(node.scale[0]), static_cast<float>(node.scale[1]), static_cast<float>(node.scale[2]));
  // Morph weights: the node's, else the mesh's, else zeros (spec 3.7.2.2).
  if (node.mesh >= 0 && node.mesh < static_cast<int>(model.meshes.size())) {
    const tinygltf::Mesh& mesh = model.meshes[node.mesh];
    const std::vector<double>& w = !node.weights.empty() ? node.weights : mesh.weights;
    for (double x : w) p.weights.push_back(static_cast<float>(x));
    std::size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
    if (p.weights.size() < targets) p.weights.resize(targets, 0.0f);
  }
  return p;
}

// Triangle list indices for a primitive in mode 4 (list), 5 (strip) or 6 (fan).
std::vector<std::uint32_t> triangle_list(const std::vector<std::uint32_t>& in, int mode) {
  if (mode == TINYGLTF_MODE_TRIANGLES) return {in.begin(), in.begin() + (in.size() / 3) * 3};
  std::vector<std::uint32_t> out;
  for (std::size_t i = 2; i < in.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // glTF spec 3.7.2.1: odd triangles swap their first two vertices to keep the winding.
      if (i % 2 == 0) out.insert(out.end(), {in[i - 2], in[i - 1], in[i]});
      else out.insert(out.end(), {in[i - 1], in[i - 2], in[i]});
    } else {
      out.insert(out.end(), {in[0], in[i - 1], in[i]});
    }
  }
  return out;
}

// Gives every triangle corner its own vertex (for flat normals), carrying every per-vertex array.
template <typename T>
void deindex(std::vector<T>& values, const std::vector<std::uint32_t>& indices) {
  if (values.empty()) return;
  std::vector<T> out;
  out.reserve(indices.size());
  for (std::uint32_t i : indices) out.push_back(values[i]);
  values = std::move(out);
}

class AssetReader {
 public:
  AssetReader(const tinygltf::Model& model, std::string file, const WarningFn& warn, const DecodedImages& images)
      : model_(model), file_(std::move(file)), warn_(warn), images_(images) {}

  GltfAsset read() {
    GltfAsset a;
    a.source = file_;
    for (const auto& required : model_.extensionsRequired)
      if (!extension_supported(required))
        throw InputError(file_ + ": requires extension " + required + ", which pbgi does not support");
    for (const auto& failure : images_.failures) warn_(file_ + ": " + failure + "; materials using it use their factors only");
    read_textures(a);
    for (std::size_t m = 0; m < model_.materials.size(); ++m) {
      a.materials.push_back(convert_material(model_.materials[m]));
      a.materials.back().subsurface = read_subsurface(model_.materials[m], file_ + ": " + indexed("materials", m));
      read_pbgi_extras(model_.materials[m], a.materials.back(), file_ + ": " + indexed("materials", m));
      const Material& mat = a.materials.back();
      for (const TextureRef* ref : {&mat.base_colour_texture, &mat.emissive_texture, &mat.metallic_roughness_texture,
                                    &mat.normal_texture, &mat.occlusion_texture})
        if (ref->texture >= static_cast<int>(a.textures.size()))
          fail(indexed("materials", m), "texture " + std::to_string(ref->texture) + " does not exist");
    }
    // The glTF default material (spec 3.9.1) for primitives that name none.
    a.materials.push_back(plain_material("(default)", vec3(1.0f), 1.0f, 1.0f));
    const std::uint32_t default_material = static_cast<std::uint32_t>(a.materials.size() - 1);

    check_memory();
    for (std::size_t m = 0; m < model_.meshes.size(); ++m) {
      std::vector<PrimitiveAsset> primitives;
      for (std::size_t p = 0; p < model_.meshes[m].primitives.size(); ++p) {
        std::string where = indexed("meshes", m) + "." + indexed("primitives", p);
        PrimitiveAsset prim;
        if (read_primitive(model_.meshes[m].primitives[p], where, default_material, prim)) {
          prim.proxy_mesh = read_proxy_mesh(model_.meshes[m].primitives[p].extras, m, model_.meshes.size(), file_ + ": " + where);
          primitives.push_back(std::move(prim));
        }
      }
      // A subdivision cage (scenes/subdivision_extras.h): every primitive of the mesh.
      const auto mark = read_subdivision_mark(model_.meshes[m].extras, file_ + ": " + indexed("meshes", m));
      for (PrimitiveAsset& prim : primitives) prim.mesh.subdivision = mark;
      a.meshes.push_back(std::move(primitives));
    }
    check_proxies(a);
    read_nodes(a);
    a.groups = read_groups(model_, a.parents, file_);
    for (std::size_t s = 0; s < model_.skins.size(); ++s) a.skins.push_back(read_skin(s, a));
    for (std::size_t i = 0; i < model_.animations.size(); ++i) a.animations.push_back(read_animation(i, a));
    for (std::size_t c = 0; c < model_.cameras.size(); ++c) a.cameras.push_back(read_camera(c));
    for (std::size_t l = 0; l < model_.lights.size(); ++l) a.lights.push_back(read_light(l));
    for (const auto& s : model_.scenes) {
      for (int n : s.nodes)
        if (n < 0 || n >= static_cast<int>(model_.nodes.size()))
          throw InputError(file_ + ": scene '" + s.name + "' names node " + std::to_string(n) + ", which does not exist");
      a.scenes.push_back(SceneRoots{s.name, s.nodes});
    }
    a.default_scene = model_.defaultScene >= 0 ? model_.defaultScene : 0;
    if (!a.scenes.empty() && a.default_scene >= static_cast<int>(a.scenes.size()))
      throw InputError(file_ + ": the default scene " + std::to_string(a.default_scene) + " does not exist");
    return a;
  }

 private:
  void fail(const std::string& where, const std::string& why) const { throw InputError(file_ + ": " + where + ": " + why); }

  // A mesh as its accessor counts say it will load: vertices (for a primitive without NORMAL,
  // three per triangle: flat normals split every corner), triangles, the bytes it keeps, and the
  // most its largest primitive holds while it is read (the accessors as doubles, then copied).
  struct MeshCount {
    std::uint64_t vertices = 0, triangles = 0, kept = 0, reading = 0;
  };
  std::uint64_t accessor_count(int index) const {
    return index >= 0 && static_cast<std::size_t>(index) < model_.accessors.size() ? model_.accessors[index].count : 0;
  }
  MeshCount count_mesh(const tinygltf::Mesh& mesh) const {
    MeshCount out;
    for (const tinygltf::Primitive& prim : mesh.primitives) {
      const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
      auto position = prim.attributes.find("POSITION");
      const std::uint64_t count = position == prim.attributes.end() ? 0 : accessor_count(position->second);
      const std::uint64_t corners = prim.indices >= 0 ? accessor_count(prim.indices) : count;
      const std::uint64_t triangles = mode == TINYGLTF_MODE_TRIANGLES ? corners / 3
                                      : mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN
                                          ? (corners > 2 ? corners - 2 : 0) : 0;
      const std::uint64_t vertices = prim.attributes.count("NORMAL") ? count : 3 * triangles;
      std::uint64_t per_vertex = sizeof(vec3) + sizeof(vec3) + sizeof(vec4) + prim.targets.size() * 3 * sizeof(vec3);
      for (const auto& [name, accessor] : prim.attributes) {
        if (name.rfind("TEXCOORD_", 0) == 0) per_vertex += sizeof(vec2);
        else if (name == "COLOR_0") per_vertex += sizeof(vec4);
        else if (name.rfind("JOINTS_", 0) == 0 || name.rfind("WEIGHTS_", 0) == 0) per_vertex += sizeof(vec4);
      }
      out.vertices += vertices;
      out.triangles += triangles;
      out.kept += vertices * per_vertex + 3 * triangles * sizeof(std::uint32_t);
      // The largest accessor (VEC4) as doubles, floats and vectors; the arrays copied once more
      // (flat normals, tangent splits); the indices as doubles, integers and a triangle list.
      const std::uint64_t reading = count * 4 * (sizeof(double) + 2 * sizeof(float)) + vertices * per_vertex +
                                    corners * (sizeof(double) + 2 * sizeof(std::uint32_t));
      out.reading = std::max(out.reading, reading);
    }
    return out;
  }

  // Before any accessor is read: the meshes as loaded and as the file's smallest scene instances
  // them (every root node when it has no scenes), from the accessor counts, against the memory
  // budget on top of the decoded textures. So a small file whose counts, times its instances,
  // would not fit stops here at once; instantiate checks the chosen scene exactly.
  void check_memory() const {
    std::vector<MeshCount> meshes;
    std::uint64_t kept = images_.kept_bytes, reading = 0;
    for (const tinygltf::Mesh& mesh : model_.meshes) {
      meshes.push_back(count_mesh(mesh));
      kept += meshes.back().kept;
      reading = std::max(reading, meshes.back().reading);
    }
    std::vector<std::vector<int>> root_sets;
    for (const tinygltf::Scene& scene : model_.scenes) root_sets.push_back(scene.nodes);
    if (root_sets.empty()) {
      std::vector<char> child(model_.nodes.size(), 0);
      for (const tinygltf::Node& node : model_.nodes)
        for (int c : node.children)
          if (c >= 0 && static_cast<std::size_t>(c) < child.size()) child[c] = 1;
      root_sets.emplace_back();
      for (std::size_t n = 0; n < child.size(); ++n)
        if (!child[n]) root_sets.back().push_back(static_cast<int>(n));
    }
    std::uint64_t vertices = 0, triangles = 0, instances = 0;
    for (std::size_t s = 0; s < root_sets.size(); ++s) {
      // Depth first; at most one visit per node, so a cycle (rejected by read_nodes) ends it.
      std::uint64_t v = 0, t = 0, i = 0;
      std::vector<int> stack(root_sets[s].rbegin(), root_sets[s].rend());
      for (std::size_t visits = 0; !stack.empty() && visits < model_.nodes.size(); ++visits) {
        const int n = stack.back();
        stack.pop_back();
        if (n < 0 || static_cast<std::size_t>(n) >= model_.nodes.size()) continue;
        const tinygltf::Node& node = model_.nodes[n];
        if (node.mesh >= 0 && static_cast<std::size_t>(node.mesh) < meshes.size()) {
          v += meshes[node.mesh].vertices;
          t += meshes[node.mesh].triangles;
          ++i;
        }
        stack.insert(stack.end(), node.children.rbegin(), node.children.rend());
      }
      if (s == 0 || t < triangles) std::tie(vertices, triangles, instances) = std::tie(v, t, i);
    }
    memory::require(kept + reading + memory::scene_bytes(vertices, triangles),
                    file_ + ": " + std::to_string(triangles) + " triangles in " + std::to_string(instances) +
                        " mesh instances");
  }

  void read_textures(GltfAsset& a) {
    for (std::size_t t = 0; t < model_.textures.size(); ++t) {
      const tinygltf::Texture& in = model_.textures[t];
      std::string where = indexed("textures", t);
      Texture out;
      out.name = in.name;
      if (in.source >= static_cast<int>(model_.images.size())) fail(where, "image " + std::to_string(in.source) + " does not exist");
      if (in.source >= 0 && static_cast<std::size_t>(in.source) < images_.images.size()) out.image = images_.images[in.source];
      if (in.sampler >= static_cast<int>(model_.samplers.size())) fail(where, "sampler " + std::to_string(in.sampler) + " does not exist");
      if (in.sampler >= 0) {
        const tinygltf::Sampler& s = model_.samplers[in.sampler];
        out.sampler = sampler_from_gltf(s.magFilter, s.minFilter, s.wrapS, s.wrapT, file_ + ": " + indexed("samplers", in.sampler));
      }
      a.textures.push_back(std::move(out));
    }
  }

  // Artist proxies (scenes/pbgi_extras.h): each names a mesh with triangles and no proxy of its own.
  void check_proxies(GltfAsset& a) const {
    a.proxy_only.assign(a.meshes.size(), false);
    for (const auto& mesh : a.meshes)
      for (const PrimitiveAsset& prim : mesh) {
        if (prim.proxy_mesh < 0) continue;
        const std::string at = file_ + ": " + prim.mesh.name + ": extras.pbgi_proxy_mesh: mesh " + std::to_string(prim.proxy_mesh);
        std::size_t triangles = 0;
        for (const PrimitiveAsset& proxy : a.meshes[prim.proxy_mesh]) {
          if (proxy.proxy_mesh >= 0) throw InputError(at + " has a proxy itself");
          triangles += proxy.mesh.indices.size() / 3;
        }
        if (triangles == 0) throw InputError(at + " has no triangles");
        a.proxy_only[prim.proxy_mesh] = true;
      }
  }

  bool read_primitive(const tinygltf::Primitive& prim, const std::string& where, std::uint32_t default_material,
                      PrimitiveAsset& out) {
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warn_(file_ + ": " + where + ": points and lines are not rendered; skipped");
      return false;
    }
    auto position_it = prim.attributes.find("POSITION");
    if (position_it == prim.attributes.end()) fail(where, "has no POSITION attribute");
    Primitive& mesh = out.mesh;
    mesh.name = where;
    mesh.positions = to_vec3(read_float_accessor(model_, position_it->second, 3, file_));
    const std::size_t vertex_count = mesh.positions.size();
    auto attribute = [&](const std::map<std::string, int>& attributes, const std::string& name, int components) {
      auto it = attributes.find(name);
      if (it == attributes.end()) return std::vector<float>{};
      std::vector<float> values = read_float_accessor(model_, it->second, components, file_);
      if (values.size() != vertex_count * components) fail(where, name + " has a different count than POSITION");
      return values;
    };
    mesh.normals = to_vec3(attribute(prim.attributes, "NORMAL", 3));
    mesh.tangents = to_vec4(attribute(prim.attributes, "TANGENT", 4));
    for (int set = 0; prim.attributes.count("TEXCOORD_" + std::to_string(set)); ++set)
      mesh.uvs.push_back(to_vec2(attribute(prim.attributes, "TEXCOORD_" + std::to_string(set), 2)));
    if (auto colour = prim.attributes.find("COLOR_0"); colour != prim.attributes.end()) {
      const auto& accessor = model_.accessors.at(static_cast<std::size_t>(std::max(colour->second, 0)));
      int components = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(accessor.type));
      if (components != 3 && components != 4) fail(where, "COLOR_0 must be VEC3 or VEC4");
      std::vector<float> c = attribute(prim.attributes, "COLOR_0", components);
      for (std::size_t v = 0; v < vertex_count; ++v)
        mesh.colours.push_back(vec4(c[v * components], c[v * components + 1], c[v * components + 2],
                                    components == 4 ? c[v * components + 3] : 1.0f));
    }
    for (int set = 0;; ++set) {
      auto joints = prim.attributes.find("JOINTS_" + std::to_string(set));
      auto weights = prim.attributes.find("WEIGHTS_" + std::to_string(set));
      if (joints == prim.attributes.end() || weights == prim.attributes.end()) break;
      std::vector<std::uint32_t> j = read_uint_accessor(model_, joints->second, 4, file_);
      std::vector<vec4> w = to_vec4(attribute(prim.attributes, weights->first, 4));
      if (j.size() != vertex_count * 4) fail(where, joints->first + " has a different count than POSITION");
      SkinWeights sw;
      sw.weights = std::move(w);
      sw.joints.resize(vertex_count);
      for (std::size_t v = 0; v < vertex_count; ++v) sw.joints[v] = {j[4 * v], j[4 * v + 1], j[4 * v + 2], j[4 * v + 3]};
      out.skin.push_back(std::move(sw));
    }
    for (std::size_t t = 0; t < prim.targets.size(); ++t) {
      MorphTarget target;
      target.positions = to_vec3(attribute(prim.targets[t], "POSITION", 3));
      target.normals = to_vec3(attribute(prim.targets[t], "NORMAL", 3));
      std::vector<vec3> tangent_deltas = to_vec3(attribute(prim.targets[t], "TANGENT", 3));
      target.tangents = std::move(tangent_deltas);
      out.targets.push_back(std::move(target));
    }

    std::vector<std::uint32_t> indices;
    if (prim.indices >= 0) {
      indices = read_index_accessor(model_, prim.indices, file_);
      for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= vertex_count)
          fail(where, "index " + std::to_string(indices[i]) + " at position " + std::to_string(i) + " is out of range (" +
                          std::to_string(vertex_count) + " vertices)");
    } else {
      indices.resize(vertex_count);
      for (std::size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<std::uint32_t>(i);
    }
    mesh.indices = triangle_list(indices, mode);
    if (prim.material >= static_cast<int>(model_.materials.size())) fail(where, "material index is out of range");
    mesh.material = prim.material >= 0 ? static_cast<std::uint32_t>(prim.material) : default_material;

    if (mesh.normals.empty()) {
      // Flat normals (spec 3.7.2.1): every corner its own vertex, normals from the (deformed)
      // triangle at instantiation.
      out.flat_normals = true;
      deindex(mesh.positions, mesh.indices);
      deindex(mesh.tangents, mesh.indices);
      for (auto& set : mesh.uvs) deindex(set, mesh.indices);
      deindex(mesh.colours, mesh.indices);
      for (auto& target : out.targets) {
        deindex(target.positions, mesh.indices);
        deindex(target.tangents, mesh.indices);
        target.normals.clear();
      }
      for (auto& set : out.skin) {
        deindex(set.joints, mesh.indices);
        deindex(set.weights, mesh.indices);
      }
      for (std::size_t i = 0; i < mesh.indices.size(); ++i) mesh.indices[i] = static_cast<std::uint32_t>(i);
      mesh.normals.assign(mesh.positions.size(), vec3(0, 0, 1));
    }
    if (mesh.tangents.empty() && !out.flat_normals && !mesh.uvs.empty() && !mesh.indices.empty()) {
      // MikkTSpace tangents from the first uv set (the glTF spec's recommendation); vertices
      // whose corners disagree (mirrored uvs) are split, every per-vertex array following.
      std::vector<vec4> corners = generate_corner_tangents(mesh.positions, mesh.normals, mesh.uvs[0], mesh.indices);
      std::vector<vec4> per_vertex = generate_tangents(mesh.positions, mesh.normals, mesh.uvs[0], mesh.indices);
      TangentSplit split = split_vertices_by_tangent(mesh.indices, corners, per_vertex);
      auto remap = [&](auto& values) {
        if (values.empty()) return;
        std::remove_reference_t<decltype(values)> out_values;
        out_values.reserve(split.source.size());
        for (std::uint32_t v : split.source) out_values.push_back(values[v]);
        values = std::move(out_values);
      };
      remap(mesh.positions);
      remap(mesh.normals);
      for (auto& set : mesh.uvs) remap(set);
      remap(mesh.colours);
      for (auto& target : out.targets) {
        remap(target.positions);
        remap(target.normals);
        remap(target.tangents);
      }
      for (auto& set : out.skin) {
        remap(set.joints);
        remap(set.weights);
      }
      mesh.indices = std::move(split.indices);
      mesh.tangents = std::move(split.tangents);
    }
    if (mesh.tangents.empty()) mesh.tangents = tangents_from_normals(mesh.normals);
    return !mesh.indices.empty();
  }

  void read_nodes(GltfAsset& a) {
    const std::size_t n = model_.nodes.size();
    a.nodes.resize(n);
    a.parents.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const tinygltf::Node& node = model_.nodes[i];
      std::string where = indexed("nodes", i);
      NodeAsset& out = a.nodes[i];
      out.name = node.name;
      auto check = [&](int index, std::size_t count, const char* what) {
        if (index >= static_cast<int>(count)) fail(where, std::string(what) + " index " + std::to_string(index) + " is out of range");
        return index;
      };
      out.mesh = check(node.mesh, model_.meshes.size(), "mesh");
      out.skin = check(node.skin, model_.skins.size(), "skin");
      out.camera = check(node.camera, model_.cameras.size(), "camera");
      auto light = node.extensions.find("KHR_lights_punctual");
      if (light != node.extensions.end() && light->second.Has("light")) {
        out.light = light->second.Get("light").GetNumberAsInt();
        if (out.light < 0 || out.light >= static_cast<int>(model_.lights.size()))
          fail(where, "KHR_lights_punctual.lights[" + std::to_string(out.light) + "] does not exist");
      }
      out.children = node.children;
      for (int c : node.children) {
        if (c < 0 || c >= static_cast<int>(n)) fail(where, "child " + std::to_string(c) + " does not exist");
        if (a.parents[c] != -1) fail(indexed("nodes", c), "has two parents");
        a.parents[c] = static_cast<int>(i);
      }
      a.rest_poses.push_back(rest_pose(node, model_));
    }
    // Rejects cycles now rather than at every frame.
    node_world_matrices(a.rest_poses, a.parents, file_);
  }

  Skin read_skin(std::size_t index, const GltfAsset& a) {
    const tinygltf::Skin& s = model_.skins[index];
    std::string where = indexed("skins", index);
    Skin skin;
    skin.joints = s.joints;
    skin.skeleton = s.skeleton;
    if (s.inverseBindMatrices >= 0) {
      std::vector<float> m = read_float_accessor(model_, s.inverseBindMatrices, 16, file_);
      if (m.size() != 16 * s.joints.size()) fail(where, "inverseBindMatrices has a different count than joints");
      for (std::size_t j = 0; j < s.joints.size(); ++j) {
        mat4 matrix;
        for (int k = 0; k < 16; ++k) matrix[k / 4][k % 4] = m[16 * j + k];
        skin.inverse_bind.push_back(matrix);
      }
    }
    validate_skin(skin, a.nodes.size(), file_ + ": " + where);
    return skin;
  }

  Animation read_animation(std::size_t index, const GltfAsset& a) {
    const tinygltf::Animation& in = model_.animations[index];
    std::string where = file_ + ": " + indexed("animations", index);
    Animation out;
    out.name = in.name;
    for (std::size_t s = 0; s < in.samplers.size(); ++s) {
      const tinygltf::AnimationSampler& sampler = in.samplers[s];
      AnimationSampler o;
      o.times = read_float_accessor(model_, sampler.input, 1, file_);
      if (sampler.output < 0 || sampler.output >= static_cast<int>(model_.accessors.size()))
        throw InputError(where + "." + indexed("samplers", s) + ": the output accessor does not exist");
      int per_element = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(model_.accessors[sampler.output].type));
      if (per_element <= 0) throw InputError(where + "." + indexed("samplers", s) + ": bad output accessor type");
      o.values = read_float_accessor(model_, sampler.output, per_element, file_);
      if (sampler.interpolation == "STEP") o.interpolation = Interpolation::Step;
      else if (sampler.interpolation == "CUBICSPLINE") o.interpolation = Interpolation::CubicSpline;
      else o.interpolation = Interpolation::Linear;
      // Weights samplers are scalar accessors holding all targets per key: components from the count.
      std::size_t keys = o.times.size() * (o.interpolation == Interpolation::CubicSpline ? 3 : 1);
      o.components = per_element == 1 && keys > 0 ? static_cast<int>(o.values.size() / keys) : per_element;
      out.samplers.push_back(std::move(o));
    }
    for (const auto& c : in.channels) {
      AnimationChannel ch;
      ch.node = c.target_node;
      ch.sampler = c.sampler;
      if (c.target_path == "translation") ch.path = AnimatedPath::Translation;
      else if (c.target_path == "rotation") ch.path = AnimatedPath::Rotation;
      else if (c.target_path == "scale") ch.path = AnimatedPath::Scale;
      else if (c.target_path == "weights") ch.path = AnimatedPath::Weights;
      else {
        warn_(where + ": animated path '" + c.target_path + "' is not supported; channel ignored");
        continue;
      }
      out.channels.push_back(ch);
    }
    finalise_animation(out, a.rest_poses, where);
    return out;
  }

  Camera read_camera(std::size_t index) {
    std::string where = file_ + ": " + indexed("cameras", index);
    const tinygltf::Camera& c = model_.cameras[index];
    Camera camera;
    camera.name = c.name;
    if (c.type == "orthographic") {
      camera.type = Camera::Type::Orthographic;
      camera.xmag = static_cast<float>(c.orthographic.xmag);
      camera.ymag = static_cast<float>(c.orthographic.ymag);
      camera.znear = static_cast<float>(c.orthographic.znear);
      camera.zfar = static_cast<float>(c.orthographic.zfar);
      if (!(camera.xmag != 0 && camera.ymag != 0 && camera.zfar > camera.znear))
        throw InputError(where + ": orthographic camera needs non-zero xmag, ymag and zfar > znear");
    } else {
      camera.yfov = static_cast<float>(c.perspective.yfov);
      camera.znear = static_cast<float>(c.perspective.znear);
      camera.zfar = static_cast<float>(c.perspective.zfar);
      if (!(camera.yfov > 0 && camera.yfov < 3.14f && camera.znear > 0 && (camera.zfar == 0 || camera.zfar > camera.znear)))
        throw InputError(where + ": perspective camera needs 0 < yfov < pi, znear > 0 and zfar > znear");
    }
    return camera;
  }

  Light read_light(std::size_t index) {
    std::string where = file_ + ": KHR_lights_punctual." + indexed("lights", index);
    const tinygltf::Light& l = model_.lights[index];
    Light out;
    out.name = l.name;
    if (l.type == "point") out.type = Light::Type::Point;
    else if (l.type == "spot") out.type = Light::Type::Spot;
    else if (l.type == "directional") out.type = Light::Type::Directional;
    else throw InputError(where + ": unknown light type '" + l.type + "'");
    if (l.color.size() == 3) out.colour = vec3(static_cast<float>(l.color[0]), static_cast<float>(l.color[1]), static_cast<float>(l.color[2]));
    out.intensity = static_cast<float>(l.intensity);
    out.range = static_cast<float>(l.range);
    out.inner_cone = static_cast<float>(l.spot.innerConeAngle);
    out.outer_cone = static_cast<float>(l.spot.outerConeAngle);
    if (!(std::isfinite(out.intensity) && out.intensity >= 0 && glm::all(glm::greaterThanEqual(out.colour, vec3(0.0f)))))
      throw InputError(where + ": colour and intensity must be finite and non-negative");
    if (out.type == Light::Type::Spot && !(out.inner_cone >= 0 && out.inner_cone < out.outer_cone && out.outer_cone <= 1.5707964f))
      throw InputError(where + ": spot cone angles must satisfy 0 <= inner < outer <= pi/2");
    return out;
  }

  const tinygltf::Model& model_;
  std::string file_;
  const WarningFn& warn_;
  const DecodedImages& images_;
};

GltfAsset read_model(bool ok, const std::string& err, const std::string& warn_text, const tinygltf::Model& model,
                     const std::string& name, const WarningFn& warn, const DecodedImages& images) {
  auto one_line = [](std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
  };
  if (images.over_budget) throw memory::OverBudget(name + ": " + *images.over_budget);
  if (images.bad_view) throw InputError(name + ": " + *images.bad_view);
  if (!ok) throw InputError(name + ": " + (err.empty() ? std::string("not a valid glTF file") : one_line(err)));
  // glTF 1.0 (and any other major version) has another layout that tinygltf would misread.
  const std::string& version = model.asset.version;
  if (version.rfind("2.", 0) != 0)
    throw InputError(name + ": asset.version \"" + version + "\": not a glTF 2.x file");
  if (!warn_text.empty()) warn(name + ": " + one_line(warn_text));
  return AssetReader(model, name, warn, images).read();
}

}  // namespace

std::uint64_t asset_bytes(const GltfAsset& asset) {
  auto bytes = [](const auto& values) { return static_cast<std::uint64_t>(values.size() * sizeof(values[0])); };
  std::uint64_t total = 0;
  for (const auto& mesh : asset.meshes)
    for (const PrimitiveAsset& prim : mesh) {
      const Primitive& p = prim.mesh;
      total += bytes(p.positions) + bytes(p.normals) + bytes(p.tangents) + bytes(p.colours) + bytes(p.indices);
      for (const auto& set : p.uvs) total += bytes(set);
      for (const MorphTarget& t : prim.targets) total += bytes(t.positions) + bytes(t.normals) + bytes(t.tangents);
      for (const SkinWeights& w : prim.skin) total += bytes(w.joints) + bytes(w.weights);
    }
  std::vector<const TextureImage*> images;
  for (const Texture& t : asset.textures)
    if (t.image && std::find(images.begin(), images.end(), t.image.get()) == images.end()) {
      images.push_back(t.image.get());
      total += bytes(t.image->rgba);
    }
  return total;
}

GltfAsset load_gltf_asset_file(const std::string& path, const WarningFn& warn) {
  require_input_file(path);
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {0, 0, 0, 0};
  in.read(magic, 4);
  if (!in) throw InputError(path + ": cannot read the file (empty or unreadable)");
  bool binary = magic[0] == 'g' && magic[1] == 'l' && magic[2] == 'T' && magic[3] == 'F';
  if (binary) {  // GLB's container version (glTF 2.0 spec 4.4.2), which tinygltf does not check
    unsigned char v[4] = {0, 0, 0, 0};
    in.read(reinterpret_cast<char*>(v), 4);
    const std::uint32_t container = v[0] | v[1] << 8 | v[2] << 16 | static_cast<std::uint32_t>(v[3]) << 24;
    if (in && container != 2)
      throw InputError(path + ": GLB container version " + std::to_string(container) + ": not a glTF 2.0 binary file");
  }
  tinygltf::TinyGLTF gltf;
  DecodedImages images;
  gltf.SetImageLoader(decode_image, &images);
  tinygltf::Model model;
  images.model = &model;
  std::string err, warn_text;
  bool ok = binary ? gltf.LoadBinaryFromFile(&model, &err, &warn_text, path)
                   : gltf.LoadASCIIFromFile(&model, &err, &warn_text, path);
  return read_model(ok, err, warn_text, model, path, warn, images);
}

GltfAsset load_gltf_asset_text(const std::string& text, const std::string& name, const std::string& base_dir,
                               const WarningFn& warn) {
  tinygltf::TinyGLTF gltf;
  DecodedImages images;
  gltf.SetImageLoader(decode_image, &images);
  tinygltf::Model model;
  images.model = &model;
  std::string err, warn_text;
  bool ok = gltf.LoadASCIIFromString(&model, &err, &warn_text, text.data(), static_cast<unsigned>(text.size()), base_dir);
  return read_model(ok, err, warn_text, model, name, warn, images);
}

}  // namespace pbgi::scenes
