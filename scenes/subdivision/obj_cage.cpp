#include "scenes/subdivision/obj_cage.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/input_file.h"
#include "scenes/obj_line.h"
#include "scenes/subdivision/cage_validation.h"

namespace pbgi::scenes::subdivision {
namespace {

using Line = ObjLine;

// "v", "v/vt", "v//vn", "v/vt/vn" -> the 0-based vertex index (negative: relative to the end).
int face_vertex(const Line& line, std::size_t i, int vertex_count) {
  const std::string& word = line.words[i];
  // The cage reads only the vertex; a texture or normal index beside it must still be one
  // (empty, or an integer), at most two of them.
  std::size_t slashes = 0;
  for (std::size_t at = word.find('/'); at != std::string::npos; at = word.find('/', at + 1)) {
    const std::size_t next = std::min(word.find('/', at + 1), word.size());
    const std::string part = word.substr(at + 1, next - at - 1);
    int ignored = 0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), ignored);
    if (++slashes > 2 || (!part.empty() && (ec != std::errc() || end != part.data() + part.size())))
      line.fail("malformed face vertex '" + word + "' (expected v, v/vt, v//vn or v/vt/vn)");
  }
  return obj_index(line, word.substr(0, word.find('/')), vertex_count, "vertex index", "vertices");
}

// A tag line's arguments, checked against its I/F/S counts.
struct Tag {
  std::string name;
  std::vector<int> ints;
  std::vector<float> floats;
  std::vector<std::string> strings;
};

Tag parse_tag(const Line& line) {
  Tag tag;
  if (line.words.size() < 3) line.fail("a tag needs a name and counts: t NAME ints/floats/strings ...");
  tag.name = line.words[1];
  int counts[3] = {0, 0, 0};
  std::istringstream spec(line.words[2]);
  char slash1 = 0, slash2 = 0;
  if (!(spec >> counts[0] >> slash1 >> counts[1] >> slash2 >> counts[2]) || slash1 != '/' || slash2 != '/' || counts[0] < 0 ||
      counts[1] < 0 || counts[2] < 0)
    line.fail("tag " + tag.name + ": malformed counts '" + line.words[2] + "' (expected ints/floats/strings)");
  const std::size_t expected = 3 + static_cast<std::size_t>(counts[0]) + counts[1] + counts[2];
  if (line.words.size() != expected)
    line.fail("tag " + tag.name + ": counts " + line.words[2] + " call for " + std::to_string(expected - 3) + " arguments, the line has " +
              std::to_string(line.words.size() - 3));
  std::size_t w = 3;
  for (int i = 0; i < counts[0]; ++i) tag.ints.push_back(line.number_at<int>(w++, "integer argument"));
  for (int i = 0; i < counts[1]; ++i) tag.floats.push_back(line.number_at<float>(w++, "float argument"));
  for (int i = 0; i < counts[2]; ++i) tag.strings.push_back(line.words[w++]);
  return tag;
}

void expect_counts(const Line& line, const Tag& tag, std::size_t ints, std::size_t floats, std::size_t strings) {
  if (tag.ints.size() != ints || tag.floats.size() != floats || tag.strings.size() != strings)
    line.fail("tag " + tag.name + " takes " + std::to_string(ints) + "/" + std::to_string(floats) + "/" + std::to_string(strings) + " arguments");
}

// Applies one tag to the cage. `scheme_from_file` receives a `t scheme` line's scheme.
void apply_tag(const Line& line, const Tag& tag, Cage& cage, std::optional<Scheme>& scheme_from_file, const WarningFn& warn) {
  if (tag.name == "crease") {
    if (tag.ints.size() < 2 || tag.floats.size() != 1 || !tag.strings.empty())
      line.fail("tag crease takes a chain of at least 2 vertices and one sharpness (t crease N/1/0 v0 v1 ... s)");
    for (std::size_t i = 0; i + 1 < tag.ints.size(); ++i) cage.creases.push_back({tag.ints[i], tag.ints[i + 1], tag.floats[0], line.number});
  } else if (tag.name == "corner") {
    if (tag.ints.empty() || !(tag.floats.size() == 1 || tag.floats.size() == tag.ints.size()) || !tag.strings.empty())
      line.fail("tag corner takes vertices and one sharpness for all or one per vertex (t corner N/1/0 v... s)");
    for (std::size_t i = 0; i < tag.ints.size(); ++i)
      cage.corners.push_back({tag.ints[i], tag.floats[tag.floats.size() == 1 ? 0 : i], line.number});
  } else if (tag.name == "hole") {
    if (tag.ints.empty() || !tag.floats.empty() || !tag.strings.empty()) line.fail("tag hole takes face indices (t hole N/0/0 f...)");
    for (int f : tag.ints) cage.holes.push_back({f, line.number});
  } else if (tag.name == "interpolateboundary") {
    expect_counts(line, tag, 1, 0, 0);
    switch (tag.ints[0]) {
      case 0: cage.boundary = BoundaryInterpolation::None; break;
      case 1: cage.boundary = BoundaryInterpolation::EdgeAndCorner; break;
      case 2: cage.boundary = BoundaryInterpolation::EdgeOnly; break;
      default: line.fail("interpolateboundary " + std::to_string(tag.ints[0]) + " is out of range (0 none, 1 edge and corner, 2 edge only)");
    }
  } else if (tag.name == "creasemethod") {
    expect_counts(line, tag, 0, 0, 1);
    if (tag.strings[0] == "normal") cage.crease_method = CreaseMethod::Uniform;
    else if (tag.strings[0] == "chaikin") cage.crease_method = CreaseMethod::Chaikin;
    else line.fail("creasemethod '" + tag.strings[0] + "' is unknown (normal or chaikin)");
  } else if (tag.name == "smoothtriangles") {
    expect_counts(line, tag, 0, 0, 1);
    if (tag.strings[0] == "catmark") cage.triangles = TriangleSubdivision::CatmullClark;
    else if (tag.strings[0] == "smooth") cage.triangles = TriangleSubdivision::Smooth;
    else line.fail("smoothtriangles '" + tag.strings[0] + "' is unknown (catmark or smooth)");
  } else if (tag.name == "scheme") {
    expect_counts(line, tag, 0, 0, 1);
    Scheme s;
    if (!parse_scheme(tag.strings[0], s)) line.fail("scheme '" + tag.strings[0] + "' is unknown (catmark, loop or bilinear)");
    scheme_from_file = s;
  } else {
    warn(line.source + ":" + std::to_string(line.number) + ": tag '" + tag.name + "' is not supported, ignored");
  }
}

std::optional<Scheme> scheme_from_name(const std::string& name) {
  const std::string file = std::filesystem::path(name).filename().string();
  for (Scheme s : {Scheme::CatmullClark, Scheme::Loop, Scheme::Bilinear})
    if (file.rfind(std::string(scheme_name(s)) + "_", 0) == 0) return s;
  return std::nullopt;
}

}  // namespace

bool is_obj_path(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == ".obj";
}

Cage parse_obj_cage(const std::string& text, const std::string& name, const WarningFn& warn, std::optional<Scheme> scheme) {
  Cage cage;
  cage.source = name;
  std::optional<Scheme> scheme_in_file;
  std::istringstream in(text);
  std::string raw;
  for (int number = 1; std::getline(in, raw); ++number) {
    Line line{name, number, obj_words(raw)};
    if (line.words.empty()) continue;
    const std::string& kind = line.words[0];
    if (kind == "v") {
      if (line.words.size() < 4 || line.words.size() > 5) line.fail("a vertex needs 3 coordinates (v x y z)");
      cage.positions.emplace_back(line.number_at<double>(1, "coordinate"), line.number_at<double>(2, "coordinate"),
                                  line.number_at<double>(3, "coordinate"));
    } else if (kind == "f") {
      const int vertex_count = static_cast<int>(cage.positions.size());
      for (std::size_t i = 1; i < line.words.size(); ++i) cage.face_vertices.push_back(face_vertex(line, i, vertex_count));
      cage.face_sizes.push_back(static_cast<int>(line.words.size()) - 1);
      cage.face_lines.push_back(number);
    } else if (kind == "t") {
      apply_tag(line, parse_tag(line), cage, scheme_in_file, warn);
    }
  }
  cage.scheme = scheme ? *scheme : scheme_in_file ? *scheme_in_file : scheme_from_name(name).value_or(Scheme::CatmullClark);
  validate_cage(cage);
  return cage;
}

Cage read_obj_cage_file(const std::string& path, const WarningFn& warn, std::optional<Scheme> scheme) {
  return parse_obj_cage(read_text_file(path), path, warn, scheme);
}

}  // namespace pbgi::scenes::subdivision
