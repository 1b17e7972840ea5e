// The emissive triangles of a scene, for next-event estimation: a triangle is chosen with
// probability proportional to its power, then a point uniformly on it.
//
// Conventions
//  - Power of a triangle: (R + G + B of its material's emission factor) x area x sides (2 for a
//    double-sided material). The emissive texture is not in the weights (any weights that are
//    positive wherever light is emitted keep the estimate unbiased; these follow the factor).
//  - Point density, in area measure, of a point on triangle t of material m:
//        pdf_area = P_t / (P_total A_t) = (R + G + B of m's factor) x sides / P_total,
//    the same for every triangle of a material (pdf_area()).
//  - Order: triangles in primitive order, then index order; choose() reads a prefix sum in that
//    order, so a choice is a pure function of u.
#pragma once

#include <cstdint>
#include <vector>

#include "scenes/scene.h"

namespace pbgi::reference {

class Emitters {
 public:
  explicit Emitters(const scenes::Scene& scene);

  bool empty() const { return triangles_.empty(); }
  std::size_t size() const { return triangles_.size(); }

  struct Choice {
    std::uint32_t primitive;
    std::uint32_t triangle;
  };
  // The triangle for u in [0, 1).
  Choice choose(float u) const;
  // The density, in area measure, of next-event estimation's points on a triangle of `material`
  // (0 for a material that emits nothing).
  float pdf_area(const scenes::Material& material) const;

 private:
  std::vector<Choice> triangles_;
  std::vector<double> cumulative_;  // cumulative_[i]: the power of triangles 0..i
  double total_ = 0;
};

// A uniformly distributed point on a triangle for u1, u2 in [0, 1): barycentrics
// (1 - sqrt u1, u2 sqrt u1, rest) (Shirley & Chiu's square-to-triangle map, pbrt-v3 14.2).
void uniform_triangle_point(float u1, float u2, float b[3]);

}  // namespace pbgi::reference
