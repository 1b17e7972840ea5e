#include "gi/proxy_triangle_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace pbgi::gi {
namespace {

constexpr std::uint32_t kLeafSize = 4;
constexpr float kMarginScale = 1e-4f;
constexpr float kSliverSine2 = 1e-4f;  // sin^2 of the smallest angle below which a triangle is a sliver

float largest_abs(const vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// sin^2 of the smallest angle is |n|^2 / (|e1|^2 |e2|^2) for the two edges at that angle, which
// is at least |n|^2 / longest^4; the test is written without a division (false for NaN).
bool well_shaped(const vec3& a, const vec3& b, const vec3& c) {
  const vec3 n = glm::cross(b - a, c - a);
  const float longest2 = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  return glm::dot(n, n) >= kSliverSine2 * longest2 * longest2 && longest2 > 0 &&
         longest2 < std::numeric_limits<float>::infinity() && glm::dot(n, n) < std::numeric_limits<float>::infinity();
}

}  // namespace

ProxyTriangleBvh::ProxyTriangleBvh(std::vector<vec3> corners, std::vector<vec3> face_normals)
    : corners_(std::move(corners)), face_normals_(std::move(face_normals)) {
  PBGI_ASSERT(corners_.size() == 3 * face_normals_.size());
  for (std::uint32_t t = 0; t < face_normals_.size(); ++t) {
    const vec3* c = &corners_[3 * t];
    if (well_shaped(c[0], c[1], c[2])) {
      order_.push_back(t);
      for (int k = 0; k < 3; ++k) scale_ = std::max(scale_, largest_abs(c[k]));
    } else {
      slivers_.push_back(t);
    }
  }
  if (!order_.empty()) {
    nodes_.resize(1);
    build(0, 0, static_cast<std::uint32_t>(order_.size()));
  }
}

void ProxyTriangleBvh::build(std::uint32_t slot, std::uint32_t first, std::uint32_t count) {
  // Bounds of the triangles and of their centroids.
  vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  vec3 centre_lo = lo, centre_hi = hi;
  auto centroid = [&](std::uint32_t t) { return (corners_[3 * t] + corners_[3 * t + 1] + corners_[3 * t + 2]) / 3.0f; };
  for (std::uint32_t i = first; i < first + count; ++i) {
    const std::uint32_t t = order_[i];
    for (int k = 0; k < 3; ++k) {
      lo = glm::min(lo, corners_[3 * t + k]);
      hi = glm::max(hi, corners_[3 * t + k]);
    }
    centre_lo = glm::min(centre_lo, centroid(t));
    centre_hi = glm::max(centre_hi, centroid(t));
  }
  nodes_[slot].lo = lo;
  nodes_[slot].hi = hi;
  if (count <= kLeafSize) {
    nodes_[slot].first = first;
    nodes_[slot].count = count;
    return;
  }
  // Median split along the centroids' longest axis, ties by triangle index.
  const vec3 extent = centre_hi - centre_lo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : extent.y >= extent.z ? 1 : 2;
  std::sort(order_.begin() + first, order_.begin() + first + count, [&](std::uint32_t a, std::uint32_t b) {
    const float ca = centroid(a)[axis], cb = centroid(b)[axis];
    return ca < cb || (ca == cb && a < b);
  });
  // The two children are adjacent slots.
  const std::uint32_t left = static_cast<std::uint32_t>(nodes_.size());
  nodes_[slot].first = left;
  nodes_.resize(nodes_.size() + 2);
  const std::uint32_t half = count / 2;
  build(left, first, half);
  build(left + 1, first + half, count - half);
}

float ProxyTriangleBvh::lower_bound(const Node& node, const vec3& p, float margin) const {
  // Per axis, the gap between p and the grown box, computed like q - p in consider().
  vec3 gap(0.0f);
  for (int k = 0; k < 3; ++k) {
    const float lo = node.lo[k] - margin, hi = node.hi[k] + margin;
    if (p[k] < lo) gap[k] = lo - p[k];
    else if (p[k] > hi) gap[k] = p[k] - hi;
  }
  return glm::dot(gap, gap);
}

void ProxyTriangleBvh::test(const vec3& p, const vec3& normal, bool facing_only, std::uint32_t t,
                            NearestTriangle& best) const {
  if (facing_only && !(glm::dot(face_normals_[t], normal) > 0)) return;
  best.consider(p, t, &corners_[3 * t]);
}

NearestTriangle ProxyTriangleBvh::nearest(const vec3& p, const vec3& normal, bool facing_only) const {
  NearestTriangle best;
  for (std::uint32_t t : slivers_) test(p, normal, facing_only, t, best);
  if (nodes_.empty()) return best;
  const float margin = kMarginScale * (scale_ + largest_abs(p));
  // Depth-first, nearer child first; a node is skipped only when strictly farther than the best.
  struct Pending {
    std::uint32_t node;
    float bound;
  };
  std::vector<Pending> stack;
  stack.reserve(64);
  stack.push_back({0, lower_bound(nodes_[0], p, margin)});
  while (!stack.empty()) {
    const Pending top = stack.back();
    stack.pop_back();
    if (top.bound > best.d2) continue;
    const Node& node = nodes_[top.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) test(p, normal, facing_only, order_[i], best);
      continue;
    }
    const float left = lower_bound(nodes_[node.first], p, margin), right = lower_bound(nodes_[node.first + 1], p, margin);
    if (left <= right) {
      stack.push_back({node.first + 1, right});
      stack.push_back({node.first, left});
    } else {
      stack.push_back({node.first, left});
      stack.push_back({node.first + 1, right});
    }
  }
  return best;
}

}  // namespace pbgi::gi
