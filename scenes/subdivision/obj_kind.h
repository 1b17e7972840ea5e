// Which reader an OBJ file goes to: a subdivision cage (scenes/subdivision/obj_cage.h, rendered
// as its limit surface) or a polygon scene (scenes/obj_scene.h). First match wins:
//   1. the caller's choice (the program's --obj-as cage|polygons);
//   2. subdivision options given (--subdiv-scheme, --subdiv-rate, --subdiv-pixels): a cage;
//   3. a tag line (`t crease ...`, `t corner ...`, any `t`): a cage -- OpenSubdiv's OBJ
//      extension, which no polygon exporter writes;
//   4. a file name starting with catmark_, loop_ or bilinear_ (how OpenSubdiv names its shapes,
//      the prefix obj_cage.h reads the scheme from): a cage;
//   5. otherwise polygons: what Blender, Maya and the Cornell box archives write.
#pragma once

#include <optional>
#include <string>

namespace pbgi::scenes::subdivision {

enum class ObjKind { Cage, Polygons };

struct ObjKindChoice {
  ObjKind kind = ObjKind::Polygons;
  std::string reason;  // for the program's message, e.g. "it has OpenSubdiv tag lines"
};

// `text` is the file's contents, `path` its name.
ObjKindChoice choose_obj_kind(const std::string& path, const std::string& text, std::optional<ObjKind> forced,
                              bool subdivision_options);

// "cage" or "polygons" (the --obj-as values); false for anything else.
bool parse_obj_kind(const std::string& text, ObjKind& out);

}  // namespace pbgi::scenes::subdivision
