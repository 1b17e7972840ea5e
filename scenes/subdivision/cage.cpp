#include "scenes/subdivision/cage.h"

namespace pbgi::scenes::subdivision {

bool parse_scheme(const std::string& name, Scheme& out) {
  if (name == "catmark" || name == "catmull-clark") out = Scheme::CatmullClark;
  else if (name == "loop") out = Scheme::Loop;
  else if (name == "bilinear") out = Scheme::Bilinear;
  else return false;
  return true;
}

const char* scheme_name(Scheme scheme) {
  switch (scheme) {
    case Scheme::CatmullClark: return "catmark";
    case Scheme::Loop: return "loop";
    case Scheme::Bilinear: return "bilinear";
  }
  return "?";
}

std::vector<int> Cage::face_offsets() const {
  std::vector<int> offsets(face_sizes.size() + 1, 0);
  for (std::size_t f = 0; f < face_sizes.size(); ++f) offsets[f + 1] = offsets[f] + face_sizes[f];
  return offsets;
}

}  // namespace pbgi::scenes::subdivision
