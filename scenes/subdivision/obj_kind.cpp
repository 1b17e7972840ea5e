#include "scenes/subdivision/obj_kind.h"

#include <filesystem>

#include "scenes/obj_line.h"

namespace pbgi::scenes::subdivision {
namespace {

bool has_tag_line(const std::string& text) {
  for (const std::string& line : obj_lines(text)) {
    const std::vector<std::string> words = obj_words(line);
    if (!words.empty() && words[0] == "t") return true;
  }
  return false;
}

bool named_like_opensubdiv_shape(const std::string& path) {
  const std::string file = std::filesystem::path(path).filename().string();
  for (const char* prefix : {"catmark_", "loop_", "bilinear_"})
    if (file.rfind(prefix, 0) == 0) return true;
  return false;
}

}  // namespace

ObjKindChoice choose_obj_kind(const std::string& path, const std::string& text, std::optional<ObjKind> forced,
                              bool subdivision_options) {
  if (forced) return {*forced, "--obj-as"};
  if (subdivision_options) return {ObjKind::Cage, "subdivision options are given"};
  if (has_tag_line(text)) return {ObjKind::Cage, "it has OpenSubdiv tag lines"};
  if (named_like_opensubdiv_shape(path)) return {ObjKind::Cage, "it is named like OpenSubdiv's shapes"};
  return {ObjKind::Polygons, "it has no subdivision tags"};
}

bool parse_obj_kind(const std::string& text, ObjKind& out) {
  if (text == "cage") out = ObjKind::Cage;
  else if (text == "polygons") out = ObjKind::Polygons;
  else return false;
  return true;
}

}  // namespace pbgi::scenes::subdivision
