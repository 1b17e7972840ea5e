// A bounding volume hierarchy over a proxy mesh's triangles for the up-sampling search
// (gi/proxy_upsampling.h): the nearest triangle to a point, IDENTICAL to testing every triangle
// (find_upsampling_brute, the test oracle), in about O(log T) per point instead of O(T).
//
// Conventions:
//  - Exactness: the result is the minimum of (squared distance, triangle index) as
//    NearestTriangle::consider computes it (gi/proxy_closest_point.h), over the candidates. A node
//    is skipped only when its lower bound is strictly above the best distance found, so ties are
//    still visited and the visiting order cannot change the answer. The lower bound is the
//    distance to the node's box grown by a margin of 1e-4 x (largest coordinate of the mesh and
//    the point): the computed closest point can stray outside its triangle by rounding, by about
//    eps x that scale / (sine of the smallest angle), and rounding is monotone, so the computed
//    distance to a point in the grown box is never below the computed bound (same glm::dot).
//  - Slivers: triangles whose smallest angle has sine below 0.01 (including degenerate ones:
//    zero area, repeated or collinear corners, non-finite coordinates) are not in the tree; every
//    query tests them all, so the bound above need not hold for them.
//  - Build: median split on the centroid along the box's longest axis, sorted with the triangle
//    index as the tie-break, leaves of at most 4 triangles. Deterministic, O(T log^2 T).
#pragma once

#include <cstdint>
#include <vector>

#include "core/math.h"
#include "gi/proxy_closest_point.h"

namespace pbgi::gi {

class ProxyTriangleBvh {
 public:
  // corners: three per triangle; face_normals: one per triangle (not normalised).
  ProxyTriangleBvh(std::vector<vec3> corners, std::vector<vec3> face_normals);

  // The nearest triangle to p; with facing_only, among those with dot(face normal, normal) > 0.
  NearestTriangle nearest(const vec3& p, const vec3& normal, bool facing_only) const;

  std::size_t sliver_count() const { return slivers_.size(); }

 private:
  struct Node {
    vec3 lo, hi;
    std::uint32_t first = 0;  // leaf: first entry of order_; inner: index of the left child
    std::uint32_t count = 0;  // leaf: number of triangles; inner: 0 (right child is left + 1)
  };
  void build(std::uint32_t slot, std::uint32_t first, std::uint32_t count);  // fills nodes_[slot]
  void test(const vec3& p, const vec3& normal, bool facing_only, std::uint32_t t, NearestTriangle& best) const;
  float lower_bound(const Node& node, const vec3& p, float margin) const;

  std::vector<vec3> corners_, face_normals_;
  std::vector<std::uint32_t> order_;    // triangles in the tree, leaf by leaf
  std::vector<std::uint32_t> slivers_;  // triangles tested by every query
  std::vector<Node> nodes_;             // nodes_[0] is the root when order_ is not empty
  float scale_ = 0;                     // largest absolute coordinate of a corner
};

}  // namespace pbgi::gi
