// Polygon OBJ + MTL scenes (scenes/obj_scene.h, scenes/mtl_material.h) on the files of
// tests/assets/obj/ and on small texts: faces, groups and materials, normals from vn, smoothing
// groups and faces, MTL's mapping onto the shading model, textures and masks, the missing .mtl.
#include "scenes/obj_scene.h"

#include <doctest/doctest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "scenes/mtl_material.h"
#include "scenes/material_model.h"

using namespace pbgi;

namespace {

const std::string kObj = PBGI_ASSETS_DIR "/obj/";
void ignore(const std::string&) {}

scenes::Scene parse(const std::string& text, std::vector<std::string>* warnings = nullptr) {
  return scenes::parse_obj_scene(text, "test.obj", kObj, {},
                                 [&](const std::string& w) { if (warnings) warnings->push_back(w); });
}

scenes::LobeModel lobe(const scenes::Material& m) { return scenes::lobe_model(m.base_colour, m.metallic, m.roughness, m.phong); }

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

double area(const scenes::Primitive& p) {
  double a = 0;
  for (std::size_t t = 0; t < p.indices.size(); t += 3) {
    const dvec3 u(p.positions[p.indices[t]]), v(p.positions[p.indices[t + 1]]), w(p.positions[p.indices[t + 2]]);
    a += 0.5 * glm::length(glm::cross(v - u, w - u));
  }
  return a;
}

}  // namespace

TEST_CASE("OBJ scene: the Cornell box is one primitive per group, its MTL materials, double-sided") {
  std::vector<std::string> warnings;
  const scenes::Scene scene = scenes::load_obj_scene(kObj + "cornell_box.obj", {}, [&](const std::string& w) { warnings.push_back(w); });
  CHECK(warnings.empty());
  CHECK_FALSE(scene.camera);
  REQUIRE(scene.primitives.size() == 6);
  CHECK(scene.primitives[3].name == "group left, material red");
  REQUIRE(scene.materials.size() == 5);  // white, red, green, light, the default
  CHECK(scene.materials[1].base_colour == vec3(0.63f, 0.065f, 0.05f));
  CHECK(scene.materials[3].emission == vec3(15.0f));
  CHECK(scene.materials[4].name == "OBJ default material");
  for (const scenes::Material& m : scene.materials) CHECK(m.double_sided);
  CHECK(scene.triangle_count() == 12);
  for (const scenes::Primitive& p : scene.primitives) {
    CHECK(area(p) == doctest::Approx(p.name.find("light") != std::string::npos ? 0.09 : 1.0));
    CHECK(p.tangents.size() == p.positions.size());
    CHECK(p.uvs.empty());
  }
  // Faceted (s off): the floor's normals are its face's, +y, into the box
  for (const vec3& n : scene.primitives[0].normals) CHECK(n == vec3(0, 1, 0));
  scenes::ObjSceneOptions single;
  single.single_sided = true;
  for (const scenes::Material& m : scenes::load_obj_scene(kObj + "cornell_box.obj", single, ignore).materials)
    CHECK_FALSE(m.double_sided);
}

TEST_CASE("OBJ scene: n-gons, concave ones too, and negative indices") {
  const scenes::Scene scene = scenes::load_obj_scene(kObj + "ngon_negative.obj", {}, ignore);
  REQUIRE(scene.primitives.size() == 1);
  const scenes::Primitive& p = scene.primitives[0];
  CHECK(p.indices.size() == 3 * (4 + 3));
  CHECK(area(p) == doctest::Approx(3.0 + 1.25));
  CHECK(p.positions.size() == 11);
  for (std::size_t t = 0; t < p.indices.size(); t += 3) {
    const vec3 n = glm::cross(p.positions[p.indices[t + 1]] - p.positions[p.indices[t]],
                              p.positions[p.indices[t + 2]] - p.positions[p.indices[t]]);
    CHECK(n.y > 0);  // wound as the faces, counter-clockwise seen from +y
  }
}

TEST_CASE("OBJ scene: numbers are read correctly rounded, indices and counts checked with the line") {
  const scenes::Scene scene = parse("v 0.1 1e-5 -2.5e+3\nv 0.30000001 0 0\nv 0 0.7 0\nf 1 2 3\n");
  const vec3 p = scene.primitives[0].positions[0];
  CHECK(p == vec3(0.1f, 1e-5f, -2.5e3f));
  CHECK(error_of("v 0 0 0\nv 1 0 0\nf 1 2 3\n") == "test.obj:3: vertex index 3 is out of range (2 vertices so far)");
  CHECK(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n") == "test.obj:4: vertex index -4 is out of range (3 vertices so far)");
  CHECK(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n") == "test.obj:4: malformed texture coordinate index 'x'");
  CHECK(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n").find("malformed face item") != std::string::npos);
  CHECK(error_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n") == "test.obj:4: a face needs at least 3 vertices, this one has 2");
  CHECK(error_of("v 0 0 1e999\n") == "test.obj:1: malformed coordinate '1e999'");
  CHECK(error_of("v 0 0 0\n") == "test.obj: the file has no faces");
  CHECK(error_of("vn 0 1\n") == "test.obj:1: a normal needs 3 numbers (vn x y z)");
  std::string big = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  for (int i = 0; i < 256; ++i) big += " 1";
  CHECK(error_of(big + "\n") == "test.obj:4: a face has 256 vertices, more than 255");
}

TEST_CASE("OBJ scene: vn as given, smoothing groups smooth, s off is faceted, faces turn to their vn") {
  // Two faces meeting at a ridge along x at y = 1, 90 degrees between them, fronts facing -y
  const std::string ridge = "v 0 0 0\nv 1 0 0\nv 1 1 1\nv 0 1 1\nv 1 0 2\nv 0 0 2\n";
  const std::string faces = "f 1 2 3 4\nf 4 3 5 6\n";
  const scenes::Scene faceted = parse(ridge + "s off\n" + faces);
  CHECK(faceted.primitives[0].positions.size() == 8);  // the ridge's corners twice, one per face
  const scenes::Scene smooth = parse(ridge + "s 1\n" + faces);
  const scenes::Primitive& s = smooth.primitives[0];
  REQUIRE(s.positions.size() == 6);  // shared
  for (std::size_t v = 0; v < s.positions.size(); ++v)
    if (s.positions[v].y == 1.0f) CHECK(glm::length(s.normals[v] - vec3(0, -1, 0)) < 1e-6f);  // the mean on the ridge
  // The same ridge with the second face wound the other way: still smooth, each face's
  // normals on its own front
  const scenes::Scene mixed = parse(ridge + "s 1\nf 1 2 3 4\nf 6 5 3 4\n");
  const scenes::Primitive& m = mixed.primitives[0];
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const vec3 n = glm::cross(m.positions[m.indices[t + 1]] - m.positions[m.indices[t]],
                              m.positions[m.indices[t + 2]] - m.positions[m.indices[t]]);
    for (int k = 0; k < 3; ++k) {
      CHECK(glm::dot(m.normals[m.indices[t + k]], n) > 0);
      if (m.positions[m.indices[t + k]].y == 1.0f) CHECK(std::abs(m.normals[m.indices[t + k]].y) > 0.999f);
    }
  }
  // vn as given (normalised); a face wound against all its vn is turned to face them
  const scenes::Scene given = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 -2\nf 1//1 2//1 3//1\n");
  const scenes::Primitive& g = given.primitives[0];
  for (const vec3& n : g.normals) CHECK(n == vec3(0, 0, -1));
  const vec3 wound = glm::cross(g.positions[g.indices[1]] - g.positions[g.indices[0]], g.positions[g.indices[2]] - g.positions[g.indices[0]]);
  CHECK(wound.z < 0);
}

TEST_CASE("OBJ scene: MTL's Kd, Ks, Ns, illum, Ke, d and Tr as the talk's shading model") {
  const std::vector<scenes::MtlValues> v = scenes::scan_mtl(
      "newmtl a\nKd 0.5 0.25 0.125\nKs 0.2\nNs 64\nnewmtl b\nKs 0.3 0.3 0.3\nNs 64\nillum 1\nKe 2 3 4\nTr 0.75\n"
      "newmtl c\nKd 0.5\nKs 0.25\nNs 0.5\nd 0.6\n",
      "test.mtl");
  REQUIRE(v.size() == 3);
  const scenes::LobeModel a = lobe(scenes::mtl_material(v[0], false));
  CHECK(a.diffuse == vec3(0.5f, 0.25f, 0.125f));
  CHECK(a.specular == vec3(0.2f));
  CHECK(a.smoothness == 64.0f);
  const scenes::Material b = scenes::mtl_material(v[1], false);
  CHECK(lobe(b).specular == vec3(0.0f));  // illum 1: no highlight
  CHECK(b.emission == vec3(2, 3, 4));
  CHECK(b.alpha_mode == scenes::Material::AlphaMode::Mask);
  CHECK(b.base_alpha == 0.25f);
  CHECK(b.base_colour == vec3(0.8f));  // no Kd: the default
  const scenes::Material c = scenes::mtl_material(v[2], true);
  const scenes::LobeModel cs = lobe(c);
  CHECK(cs.diffuse == vec3(0.75f));  // Ns below 1: the highlight is diffuse
  CHECK(cs.specular == vec3(0.0f));
  CHECK(c.base_alpha == 0.6f);
  CHECK_FALSE(c.double_sided);
  // the roughness stands for the same lobe: lobe_model's smoothness from it is Ns
  const scenes::LobeModel from_roughness = scenes::lobe_model(vec3(1), 0.0f, scenes::mtl_material(v[0], false).roughness);
  CHECK(from_roughness.smoothness == doctest::Approx(64.0f).epsilon(1e-4));
  auto mtl_error = [](const std::string& text) {
    try {
      scenes::scan_mtl(text, "test.mtl");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(mtl_error("newmtl a\nKd 1 2\n") == "test.mtl:2: Kd needs 1 or 3 numbers (Kd r g b)");
  CHECK(mtl_error("newmtl a\nKe 1 -2 3\n") == "test.mtl:2: Ke component '-2' is negative");
  CHECK(mtl_error("newmtl a\nKd spectral x.rfl\n") == "test.mtl:2: Kd spectral is not supported (give r g b)");
  CHECK(mtl_error("newmtl a\nd nan\n") == "test.mtl:2: d value 'nan' is not finite");
  CHECK(mtl_error("newmtl\n") == "test.mtl:1: newmtl needs a name");
}

TEST_CASE("OBJ scene: map_Kd is the base colour texture, v flipped to glTF's, map_d and d are masks") {
  const scenes::Scene textured = scenes::load_obj_scene(kObj + "textured_quad.obj", {}, ignore);
  REQUIRE(textured.textures.size() == 1);
  const scenes::Material& m = textured.materials[0];
  REQUIRE(m.base_colour_texture.texture == 0);
  CHECK(textured.textures[0].sampler.wrap_s == scenes::Wrap::ClampToEdge);
  const scenes::TextureImage& image = *textured.textures[0].image;
  REQUIRE(image.width == 2);
  CHECK(scenes::fetch_texel(image, 0, 0, scenes::ColourSpace::Srgb) == vec4(1, 0, 0, 1));  // top-left red
  const scenes::Primitive& p = textured.primitives[0];
  for (std::size_t v = 0; v < p.positions.size(); ++v)
    CHECK(p.uvs[0][v] == vec2(p.positions[v].x, 1.0f - p.positions[v].y));  // vt (0, 1) at the top-left: uv (0, 0)

  const scenes::Scene masked = scenes::load_obj_scene(kObj + "masked_quads.obj", {}, ignore);
  REQUIRE(masked.materials.size() == 4);
  CHECK(masked.materials[0].alpha_mode == scenes::Material::AlphaMode::Opaque);
  const scenes::Material& by_map = masked.materials[1];
  CHECK(by_map.alpha_mode == scenes::Material::AlphaMode::Mask);
  REQUIRE(by_map.base_colour_texture.texture >= 0);
  const scenes::TextureImage& mask = *masked.textures[static_cast<std::size_t>(by_map.base_colour_texture.texture)].image;
  CHECK(scenes::fetch_texel(mask, 0, 0, scenes::ColourSpace::Linear) == vec4(1, 1, 1, 1));  // white: opaque
  CHECK(scenes::fetch_texel(mask, 1, 0, scenes::ColourSpace::Linear) == vec4(1, 1, 1, 0));  // black: cut away
  CHECK(masked.materials[2].alpha_mode == scenes::Material::AlphaMode::Mask);
  CHECK(masked.materials[2].base_alpha == 0.25f);
}

TEST_CASE("OBJ scene: a missing .mtl or material is one warning, its faces the default material") {
  std::vector<std::string> warnings;
  const scenes::Scene scene = parse("mtllib nowhere.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\nusemtl blue\nf 1 3 2\n", &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("test.obj: material library") == 0);
  CHECK(warnings[0].find("nowhere.mtl not found") != std::string::npos);
  REQUIRE(scene.materials.size() == 1);
  CHECK(scene.primitives[0].material == 0);
  warnings.clear();
  parse("mtllib cornell_box.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl purple\nf 1 2 3\n", &warnings);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] == "test.obj: usemtl purple: no such material in the file's mtllib: the default material");
}
