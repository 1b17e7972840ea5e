#include "scenes/obj_scene.h"

#include <tiny_obj_loader.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/memory_budget.h"
#include "scenes/mtl_material.h"
#include "scenes/obj_mesh.h"
#include "scenes/obj_scan.h"

namespace pbgi::scenes {
namespace {

// One .mtl file as read: where its materials start in tinyobjloader's list, and pbgi's values.
struct MtlFile {
  std::string path;
  std::size_t first = 0;
  std::vector<MtlValues> values;
};

// tinyobjloader's hook for mtllib: the file next to the OBJ, scanned by pbgi (scan_mtl, whose
// errors propagate) and then by tinyobjloader for the structure and texture names.
class MtlReader : public tinyobj::MaterialReader {
 public:
  explicit MtlReader(std::string folder) : folder_(std::move(folder)) {}
  bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials, std::map<std::string, int>* names,
                  std::string* warn, std::string* err) override {
    const std::filesystem::path path = std::filesystem::path(folder_) / name;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      missing.push_back(path.string());
      return false;
    }
    std::ostringstream text;
    text << in.rdbuf();
    MtlFile file{path.string(), materials->size(), scan_mtl(text.str(), path.string())};
    std::istringstream stream(text.str());
    tinyobj::LoadMtl(names, materials, &stream, warn, err);
    if (materials->size() - file.first != file.values.size())
      throw InputError(file.path + ": tinyobjloader read " + std::to_string(materials->size() - file.first) +
                       " materials, pbgi's check " + std::to_string(file.values.size()));
    files.push_back(std::move(file));
    return true;
  }
  std::vector<std::string> missing;
  std::vector<MtlFile> files;

 private:
  std::string folder_;
};

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

// The decoded textures of the scene, each file once.
class TextureFiles {
 public:
  const TextureImage& get(const std::string& path, const std::string& what) {
    auto it = images_.find(path);
    if (it != images_.end()) return *it->second;
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(what + ": cannot read the texture " + path);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string data = bytes.str();
    auto image = std::make_shared<TextureImage>(
        decode_texture(reinterpret_cast<const unsigned char*>(data.data()), data.size(), what + ": " + path, kept_));
    kept_ += memory::texture_kept_bytes(static_cast<std::uint64_t>(image->width), static_cast<std::uint64_t>(image->height));
    return *images_.emplace(path, std::move(image)).first->second;
  }

 private:
  std::map<std::string, std::shared_ptr<const TextureImage>> images_;
  std::uint64_t kept_ = 0;
};

// map_Kd and map_d of one material as its base colour texture (appended to the scene's).
void add_textures(Scene& scene, Material& material, const tinyobj::material_t& in, const MtlFile& file,
                  const MtlValues& values, TextureFiles& files) {
  if (in.diffuse_texname.empty() && in.alpha_texname.empty()) return;
  const std::filesystem::path folder = std::filesystem::path(file.path).parent_path();
  auto texture = [&](const std::string& name, int line, const char* key) -> const TextureImage* {
    if (name.empty()) return nullptr;
    return &files.get((folder / name).string(), file.path + ":" + std::to_string(line) + ": " + key);
  };
  const TextureImage* colour = texture(in.diffuse_texname, values.map_kd_line, "map_Kd");
  const TextureImage* mask = texture(in.alpha_texname, values.map_d_line, "map_d");
  Texture t;
  t.name = in.diffuse_texname.empty() ? in.alpha_texname : in.diffuse_texname;
  t.image = std::make_shared<const TextureImage>(merge_alpha_mask(colour, mask, file.path + ":" + std::to_string(values.line)));
  if (in.diffuse_texopt.clamp) t.sampler.wrap_s = t.sampler.wrap_t = Wrap::ClampToEdge;
  material.base_colour_texture.texture = static_cast<int>(scene.textures.size());
  scene.textures.push_back(std::move(t));
}

}  // namespace

Scene parse_obj_scene(const std::string& text, const std::string& name, const std::string& folder,
                      const ObjSceneOptions& options, const WarningFn& warn) {
  // Numbers and indices checked first, then the memory the mesh will take.
  const ObjValues values = scan_obj(text, name);
  if (values.faces == 0) throw InputError(name + ": the file has no faces");
  memory::require(memory::scene_bytes(values.corners, values.corners), name + ": " + std::to_string(values.faces) + " faces");

  // The structure, by tinyobjloader, with faces as they are (pbgi triangulates them).
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> tiny_materials;
  std::string tiny_warn, tiny_err;
  std::istringstream stream(text);
  MtlReader mtl(folder);
  // An error in a file the OBJ names (its .mtl, a texture) says which OBJ led to it.
  auto from_obj = [&](const InputError& e) { return InputError(name + ": " + e.what()); };
  bool ok = false;
  try {
    ok = tinyobj::LoadObj(&attrib, &shapes, &tiny_materials, &tiny_warn, &tiny_err, &stream, &mtl, false, false);
  } catch (const memory::OverBudget&) {
    throw;
  } catch (const InputError& e) {
    throw from_obj(e);
  }
  if (!ok) throw InputError(name + ": tinyobjloader: " + (tiny_err.empty() ? "cannot read the file" : tiny_err.substr(0, tiny_err.find('\n'))));
  // Both readers must have met the same lines (they split words alike but for rare white space
  // such as a form feed): the indices tinyobjloader resolved then point into pbgi's arrays.
  const std::size_t counts[3][2] = {{attrib.vertices.size() / 3, values.positions.size()},
                                    {attrib.texcoords.size() / 2, values.texcoords.size()},
                                    {attrib.normals.size() / 3, values.normals.size()}};
  const char* kinds[3] = {"vertices", "texture coordinates", "normals"};
  for (int k = 0; k < 3; ++k)
    if (counts[k][0] != counts[k][1])
      throw InputError(name + ": tinyobjloader reads " + std::to_string(counts[k][0]) + " " + kinds[k] + ", pbgi's check " +
                       std::to_string(counts[k][1]) + " (unusual white space in a line?)");

  // Materials: the .mtl files' in order, then the default one.
  Scene scene;
  scene.source = name;
  TextureFiles textures;
  for (const MtlFile& file : mtl.files)
    for (std::size_t k = 0; k < file.values.size(); ++k) {
      Material m = mtl_material(file.values[k], options.single_sided);
      try {
        add_textures(scene, m, tiny_materials[file.first + k], file, file.values[k], textures);
      } catch (const memory::OverBudget&) {
        throw;
      } catch (const InputError& e) {
        throw from_obj(e);
      }
      scene.materials.push_back(std::move(m));
    }
  const std::uint32_t default_material = static_cast<std::uint32_t>(scene.materials.size());
  scene.materials.push_back(default_obj_material(options.single_sided));
  if (!mtl.missing.empty()) {
    warn(name + ": material library " + join(mtl.missing) + " not found: its faces use the default material (Kd 0.8 grey)");
  } else {
    std::vector<std::string> unknown;
    for (const std::string& used : values.used_materials) {
      bool found = false;
      for (const MtlFile& file : mtl.files)
        for (const MtlValues& v : file.values) found = found || v.name == used;
      if (!found) unknown.push_back(used);
    }
    if (!unknown.empty()) warn(name + ": usemtl " + join(unknown) + ": no such material in the file's mtllib: the default material");
  }

  // Faces, grouped as tinyobjloader's shapes.
  ObjFaces faces;
  for (const tinyobj::shape_t& shape : shapes) {
    ObjGroup group;
    group.name = shape.name;
    std::size_t at = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      ObjFace face;
      face.count = shape.mesh.num_face_vertices[f];
      face.first = static_cast<std::uint32_t>(faces.corners.size());
      const int material = shape.mesh.material_ids[f];
      face.material = material >= 0 && material < static_cast<int>(default_material) ? static_cast<std::uint32_t>(material) : default_material;
      face.smoothing = shape.mesh.smoothing_group_ids[f];
      for (std::uint32_t i = 0; i < face.count; ++i, ++at) {
        const tinyobj::index_t& index = shape.mesh.indices[at];
        const ObjCorner corner{index.vertex_index, index.texcoord_index, index.normal_index};
        if (corner.v < 0 || corner.v >= static_cast<int>(values.positions.size()) || corner.vt < -1 ||
            corner.vt >= static_cast<int>(values.texcoords.size()) || corner.vn < -1 ||
            corner.vn >= static_cast<int>(values.normals.size()))
          throw InputError(name + ": tinyobjloader resolves a face index pbgi's check does not (unusual white space in a line?)");
        faces.corners.push_back(corner);
      }
      group.faces.push_back(face);
    }
    faces.groups.push_back(std::move(group));
  }
  scene.primitives = obj_primitives(values, faces, scene.materials);
  return scene;
}

Scene load_obj_scene(const std::string& path, const ObjSceneOptions& options, const WarningFn& warn) {
  return parse_obj_scene(read_text_file(path), path, std::filesystem::path(path).parent_path().string(), options, warn);
}

}  // namespace pbgi::scenes
