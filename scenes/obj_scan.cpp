#include "scenes/obj_scan.h"

#include <algorithm>

#include "scenes/obj_line.h"

namespace pbgi::scenes {
namespace {

vec3 three_numbers(const ObjLine& line, const char* what) {
  return vec3(static_cast<float>(line.number_at<double>(1, what)), static_cast<float>(line.number_at<double>(2, what)),
              static_cast<float>(line.number_at<double>(3, what)));
}

// One face item "v", "v/vt", "v//vn" or "v/vt/vn", its indices checked against the counts so far.
void check_face_item(const ObjLine& line, const std::string& item, const ObjValues& values) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (std::size_t slash; (slash = item.find('/', from)) != std::string::npos; from = slash + 1)
    parts.push_back(item.substr(from, slash - from));
  parts.push_back(item.substr(from));
  // (v/ and v/vt/ are not OBJ, and tinyobjloader would read them differently)
  if (parts.size() > 3 || (parts.size() == 2 && parts[1].empty()))
    line.fail("malformed face item '" + item + "' (v, v/vt, v//vn or v/vt/vn)");
  obj_index(line, parts[0], static_cast<int>(values.positions.size()), "vertex index", "vertices");
  if (parts.size() > 1 && !parts[1].empty())
    obj_index(line, parts[1], static_cast<int>(values.texcoords.size()), "texture coordinate index", "texture coordinates");
  if (parts.size() > 2) {
    if (parts[2].empty()) line.fail("malformed face item '" + item + "' (an empty normal index)");
    obj_index(line, parts[2], static_cast<int>(values.normals.size()), "normal index", "normals");
  }
}

}  // namespace

ObjValues scan_obj(const std::string& text, const std::string& name) {
  ObjValues values;
  const std::vector<std::string> lines = obj_lines(text);
  for (std::size_t l = 0; l < lines.size(); ++l) {
    const ObjLine line{name, static_cast<int>(l) + 1, obj_words(lines[l])};
    if (line.words.empty()) continue;
    const std::string& kind = line.words[0];
    const std::size_t n = line.words.size() - 1;
    if (kind == "v") {
      if (n != 3 && n != 4 && n != 6) line.fail("a vertex needs 3 coordinates (v x y z, v x y z w or v x y z r g b)");
      for (std::size_t i = 4; i <= n; ++i) line.number_at<double>(i, n == 4 ? "weight" : "vertex colour");
      values.positions.push_back(three_numbers(line, "coordinate"));
    } else if (kind == "vt") {
      if (n < 1 || n > 3) line.fail("a texture coordinate needs 1 to 3 numbers (vt u [v [w]])");
      for (std::size_t i = 3; i <= n; ++i) line.number_at<double>(i, "texture coordinate");
      values.texcoords.emplace_back(static_cast<float>(line.number_at<double>(1, "texture coordinate")),
                                    n >= 2 ? static_cast<float>(line.number_at<double>(2, "texture coordinate")) : 0.0f);
    } else if (kind == "vn") {
      if (n != 3) line.fail("a normal needs 3 numbers (vn x y z)");
      values.normals.push_back(three_numbers(line, "normal component"));
    } else if (kind == "f") {
      if (n < 3) line.fail("a face needs at least 3 vertices, this one has " + std::to_string(n));
      if (n > kMaxObjFaceVertices)
        line.fail("a face has " + std::to_string(n) + " vertices, more than " + std::to_string(kMaxObjFaceVertices));
      for (std::size_t i = 1; i <= n; ++i) check_face_item(line, line.words[i], values);
      ++values.faces;
      values.corners += n;
    } else if (kind == "usemtl") {
      if (n >= 1 && std::find(values.used_materials.begin(), values.used_materials.end(), line.words[1]) ==
                        values.used_materials.end())
        values.used_materials.push_back(line.words[1]);
    }
  }
  return values;
}

}  // namespace pbgi::scenes
