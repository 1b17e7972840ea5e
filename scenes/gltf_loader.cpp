#include "scenes/gltf_loader.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "scenes/gltf_accessor.h"
#include "scenes/tangent_frame.h"

namespace pbgi::scenes {
namespace {

// Extensions whose absence changes nothing this loader reads, or that it implements.
bool extension_supported(const std::string& name) {
  return name == "KHR_materials_emissive_strength" || name == "KHR_lights_punctual";
}

// Index of the entry a selector names: "" -> fallback, digits -> that index, else the name.
int select(const std::string& selector, const std::vector<std::string>& names, int fallback, const std::string& what,
           const std::string& file) {
  if (selector.empty()) return fallback;
  bool digits = std::all_of(selector.begin(), selector.end(), [](unsigned char c) { return std::isdigit(c); });
  if (digits && selector.size() < 9) {
    int index = std::stoi(selector);
    if (index < static_cast<int>(names.size())) return index;
    throw InputError(file + ": " + what + " " + selector + " does not exist (the file has " + std::to_string(names.size()) + ")");
  }
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == selector) return static_cast<int>(i);
  std::string known;
  for (const auto& n : names) known += (known.empty() ? "" : ", ") + (n.empty() ? std::string("(unnamed)") : n);
  throw InputError(file + ": no " + what + " named '" + selector + "' (the file has: " + (known.empty() ? "none" : known) + ")");
}

// Textures are decoded by the project itself (later, with stb_image); tinygltf only has to keep
// going when it meets an image.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

mat4 local_transform(const tinygltf::Node& node) {
  if (node.matrix.size() == 16) {
    mat4 m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m[c][r] = static_cast<float>(node.matrix[c * 4 + r]);
    return m;
  }
  mat4 t(1.0f), r(1.0f), s(1.0f);
  if (node.translation.size() == 3)
    t[3] = vec4(static_cast<float>(node.translation[0]), static_cast<float>(node.translation[1]),
                static_cast<float>(node.translation[2]), 1.0f);
  if (node.rotation.size() == 4) {
    glm::quat q(static_cast<float>(node.rotation[3]), static_cast<float>(node.rotation[0]),
                static_cast<float>(node.rotation[1]), static_cast<float>(node.rotation[2]));
    float len2 = glm::dot(q, q);
    if (len2 > 0) q = q * (1.0f / std::sqrt(len2));
    r = glm::mat4_cast(q);
  }
  if (node.scale.size() == 3)
    for (int axis = 0; axis < 3; ++axis) s[axis][axis] = static_cast<float>(node.scale[axis]);
  return t * r * s;
}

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
  return out;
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

class Loader {
 public:
  Loader(const tinygltf::Model& model, std::string file, const WarningFn& warn, const SceneSelection& selection)
      : model_(model), file_(std::move(file)), warn_(warn), selection_(selection) {}

  Scene load() {
    Scene scene;
    scene.source = file_;
    for (const auto& required : model_.extensionsRequired)
      if (!extension_supported(required))
        throw InputError(file_ + ": requires extension " + required + ", which pbgi does not support");
    for (const auto& m : model_.materials) scene.materials.push_back(convert_material(m));
    // The glTF default material (spec 3.9.1) for primitives that name none.
    default_material_ = static_cast<std::uint32_t>(scene.materials.size());
    scene.materials.push_back(Material{"(default)", vec3(1.0f), 1.0f, 1.0f, vec3(0.0f), false});

    std::vector<int> roots;
    if (!model_.scenes.empty()) {
      std::vector<std::string> names;
      for (const auto& s : model_.scenes) names.push_back(s.name);
      int fallback = model_.defaultScene >= 0 ? model_.defaultScene : 0;
      if (fallback >= static_cast<int>(model_.scenes.size()))
        throw InputError(file_ + ": the default scene " + std::to_string(fallback) + " does not exist");
      roots = model_.scenes[select(selection_.scene, names, fallback, "scene", file_)].nodes;
    } else {
      if (!selection_.scene.empty()) throw InputError(file_ + ": the file has no scenes to choose from");
      for (int i = 0; i < static_cast<int>(model_.nodes.size()); ++i) roots.push_back(i);
    }
    for (int root : roots) visit(root, mat4(1.0f), 0, scene);

    // The camera: the first met, or the one selected among those met.
    std::vector<std::string> camera_names;
    for (const auto& c : cameras_) camera_names.push_back(c.name);
    if (!cameras_.empty()) scene.camera = cameras_[select(selection_.camera, camera_names, 0, "camera", file_)];
    else if (!selection_.camera.empty()) throw InputError(file_ + ": the scene has no camera to choose from");
    return scene;
  }

 private:
  void visit(int node_index, const mat4& parent, int depth, Scene& scene) {
    if (node_index < 0 || node_index >= static_cast<int>(model_.nodes.size()))
      throw InputError(file_ + ": node index " + std::to_string(node_index) + " is out of range");
    if (depth > static_cast<int>(model_.nodes.size()))
      throw InputError(file_ + ": nodes[" + std::to_string(node_index) + "]: the node hierarchy has a cycle");
    const tinygltf::Node& node = model_.nodes[node_index];
    mat4 world = parent * local_transform(node);
    if (node.mesh >= 0) add_mesh(node.mesh, world, scene);
    if (node.camera >= 0) {
      cameras_.push_back(convert_camera(node.camera, world));
      if (cameras_.back().name.empty()) cameras_.back().name = node.name;
    }
    auto light = node.extensions.find("KHR_lights_punctual");
    if (light != node.extensions.end() && light->second.Has("light"))
      scene.lights.push_back(convert_light(light->second.Get("light").GetNumberAsInt(), world));
    for (int child : node.children) visit(child, world, depth + 1, scene);
  }

  Camera convert_camera(int index, const mat4& world) {
    std::string where = file_ + ": cameras[" + std::to_string(index) + "]";
    if (index >= static_cast<int>(model_.cameras.size())) throw InputError(where + " does not exist");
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
    // Keep the rigid part of the node transform: the axes normalised, the translation.
    mat4 m = world;
    for (int axis = 0; axis < 3; ++axis) {
      vec3 a(m[axis]);
      float len = std::sqrt(glm::dot(a, a));
      if (!(len > 0)) throw InputError(where + ": the camera's node transform is degenerate");
      m[axis] = vec4(a / len, 0.0f);
    }
    camera.camera_to_world = m;
    return camera;
  }

  Light convert_light(int index, const mat4& world) {
    std::string where = file_ + ": KHR_lights_punctual.lights[" + std::to_string(index) + "]";
    if (index < 0 || index >= static_cast<int>(model_.lights.size())) throw InputError(where + " does not exist");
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
    out.position = vec3(world[3]);
    vec3 d = -vec3(world[2]);
    float len = std::sqrt(glm::dot(d, d));
    if (!(len > 0)) throw InputError(where + ": the light's node transform is degenerate");
    out.direction = d / len;
    return out;
  }

  void add_mesh(int mesh_index, const mat4& world, Scene& scene) {
    if (mesh_index >= static_cast<int>(model_.meshes.size()))
      throw InputError(file_ + ": mesh index " + std::to_string(mesh_index) + " is out of range");
    const tinygltf::Mesh& mesh = model_.meshes[mesh_index];
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      std::string where = "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(p) + "]";
      add_primitive(mesh.primitives[p], where, world, scene);
    }
  }

  void add_primitive(const tinygltf::Primitive& prim, const std::string& where, const mat4& world, Scene& scene) {
    auto fail = [&](const std::string& why) { throw InputError(file_ + ": " + where + ": " + why); };
    int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      warn_(file_ + ": " + where + ": points and lines are not rendered; skipped");
      return;
    }
    auto position_it = prim.attributes.find("POSITION");
    if (position_it == prim.attributes.end()) fail("has no POSITION attribute");
    Primitive out;
    out.name = where;
    out.positions = to_vec3(read_float_accessor(model_, position_it->second, 3, file_));
    std::size_t vertex_count = out.positions.size();
    auto attribute = [&](const char* name, int components) -> std::vector<float> {
      auto it = prim.attributes.find(name);
      if (it == prim.attributes.end()) return {};
      std::vector<float> values = read_float_accessor(model_, it->second, components, file_);
      if (values.size() != vertex_count * components) fail(std::string(name) + " has a different count than POSITION");
      return values;
    };
    out.normals = to_vec3(attribute("NORMAL", 3));
    out.tangents = to_vec4(attribute("TANGENT", 4));

    std::vector<std::uint32_t> indices;
    if (prim.indices >= 0) {
      indices = read_index_accessor(model_, prim.indices, file_);
      for (std::size_t i = 0; i < indices.size(); ++i)
        if (indices[i] >= vertex_count)
          fail("index " + std::to_string(indices[i]) + " at position " + std::to_string(i) + " is out of range (" +
               std::to_string(vertex_count) + " vertices)");
    } else {
      indices.resize(vertex_count);
      for (std::size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<std::uint32_t>(i);
    }
    out.indices = triangle_list(indices, mode);
    if (prim.material >= static_cast<int>(model_.materials.size())) fail("material index is out of range");
    out.material = prim.material >= 0 ? static_cast<std::uint32_t>(prim.material) : default_material_;

    if (out.normals.empty()) make_flat_normals(out);
    if (out.tangents.empty()) out.tangents = tangents_from_normals(out.normals);
    transform_to_world(out, world);
    if (!out.indices.empty()) scene.primitives.push_back(std::move(out));
  }

  // glTF spec 3.7.2.1: without normals, flat normals; each triangle gets its own vertices.
  static void make_flat_normals(Primitive& p) {
    Primitive flat;
    for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
      vec3 a = p.positions[p.indices[t]], b = p.positions[p.indices[t + 1]], c = p.positions[p.indices[t + 2]];
      vec3 n = glm::cross(b - a, c - a);
      float len = std::sqrt(glm::dot(n, n));
      n = len > 0 ? n / len : vec3(0, 0, 1);
      for (int k = 0; k < 3; ++k) {
        flat.indices.push_back(static_cast<std::uint32_t>(flat.positions.size()));
        flat.positions.push_back(p.positions[p.indices[t + k]]);
        flat.normals.push_back(n);
      }
    }
    p.positions = std::move(flat.positions);
    p.normals = std::move(flat.normals);
    p.indices = std::move(flat.indices);
    p.tangents.clear();
  }

  static void transform_to_world(Primitive& p, const mat4& world) {
    mat3 linear(world);
    mat3 normal_matrix = glm::transpose(glm::inverse(linear));
    bool mirrored = glm::determinant(linear) < 0;
    for (auto& v : p.positions) v = vec3(world * vec4(v, 1.0f));
    for (std::size_t i = 0; i < p.normals.size(); ++i) {
      vec3 n = normal_matrix * p.normals[i];
      float len = std::sqrt(glm::dot(n, n));
      p.normals[i] = len > 0 ? n / len : vec3(0, 0, 1);
      vec3 t = linear * vec3(p.tangents[i]);
      p.tangents[i] = vec4(orthonormal_tangent(p.normals[i], t), p.tangents[i].w < 0 ? -1.0f : 1.0f);
    }
    // A mirroring transform turns counter-clockwise triangles clockwise (glTF spec 3.5.3).
    if (mirrored)
      for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) std::swap(p.indices[t + 1], p.indices[t + 2]);
  }

  const tinygltf::Model& model_;
  std::string file_;
  const WarningFn& warn_;
  SceneSelection selection_;
  std::vector<Camera> cameras_;
  std::uint32_t default_material_ = 0;
};

Scene load_model(bool ok, const std::string& err, const std::string& warn_text, const tinygltf::Model& model,
                 const std::string& name, const WarningFn& warn, const SceneSelection& selection) {
  if (!ok) {
    std::string why = err.empty() ? "not a valid glTF file" : err;
    while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError(name + ": " + why);
  }
  if (!warn_text.empty()) {
    std::string w = warn_text;
    while (!w.empty() && w.back() == '\n') w.pop_back();
    std::replace(w.begin(), w.end(), '\n', ' ');
    warn(name + ": " + w);
  }
  return Loader(model, name, warn, selection).load();
}

}  // namespace

Scene load_gltf_file(const std::string& path, const WarningFn& warn, const SceneSelection& selection) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {0, 0, 0, 0};
  in.read(magic, 4);
  if (!in) throw InputError(path + ": cannot read the file (empty or unreadable)");
  bool binary = magic[0] == 'g' && magic[1] == 'l' && magic[2] == 'T' && magic[3] == 'F';
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn_text;
  bool ok = binary ? gltf.LoadBinaryFromFile(&model, &err, &warn_text, path)
                   : gltf.LoadASCIIFromFile(&model, &err, &warn_text, path);
  return load_model(ok, err, warn_text, model, path, warn, selection);
}

Scene load_gltf_text(const std::string& text, const std::string& name, const std::string& base_dir,
                     const WarningFn& warn, const SceneSelection& selection) {
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn_text;
  bool ok = gltf.LoadASCIIFromString(&model, &err, &warn_text, text.data(), static_cast<unsigned>(text.size()), base_dir);
  return load_model(ok, err, warn_text, model, name, warn, selection);
}

}  // namespace pbgi::scenes
