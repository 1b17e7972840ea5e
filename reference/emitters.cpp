#include "reference/emitters.h"

#include <algorithm>
#include <cmath>

#include "reference/ray_scene.h"

namespace pbgi::reference {
namespace {

double emitted_weight(const scenes::Material& m) {
  const double sides = m.double_sided ? 2.0 : 1.0;
  return (static_cast<double>(m.emission.x) + m.emission.y + m.emission.z) * sides;
}

}  // namespace

Emitters::Emitters(const scenes::Scene& scene) {
  for (std::size_t p = 0; p < scene.primitives.size(); ++p) {
    const scenes::Primitive& prim = scene.primitives[p];
    const double weight = emitted_weight(scene.materials[prim.material]);
    if (!(weight > 0.0)) continue;
    for (std::size_t t = 0; t < prim.indices.size() / 3; ++t) {
      const vec3 n = geometric_normal(prim, static_cast<std::uint32_t>(t));
      const double area = 0.5 * std::sqrt(static_cast<double>(glm::dot(n, n)));
      if (!(area > 0.0)) continue;
      total_ += weight * area;
      triangles_.push_back({static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(t)});
      cumulative_.push_back(total_);
    }
  }
}

Emitters::Choice Emitters::choose(float u) const {
  const double target = static_cast<double>(u) * total_;
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), target);
  const std::size_t i = std::min(static_cast<std::size_t>(it - cumulative_.begin()), triangles_.size() - 1);
  return triangles_[i];
}

float Emitters::pdf_area(const scenes::Material& material) const {
  return total_ > 0.0 ? static_cast<float>(emitted_weight(material) / total_) : 0.0f;
}

void uniform_triangle_point(float u1, float u2, float b[3]) {
  const float s = std::sqrt(u1);
  b[0] = 1.0f - s;
  b[1] = u2 * s;
  b[2] = 1.0f - b[0] - b[1];
}

}  // namespace pbgi::reference
