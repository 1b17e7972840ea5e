#include "gi/cluster_tree.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace pbgi::gi {
namespace {

constexpr int kMortonBits = 30;  // 10 per axis

// Spreads the low 10 bits of x so that bit i lands at bit 3i.
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

std::uint32_t quantise(float value, float lo, float extent) {
  if (!(extent > 0.0f)) return 0;
  const float q = (value - lo) / extent * 1023.0f;
  if (!(q > 0.0f)) return 0;
  return q >= 1023.0f ? 1023u : static_cast<std::uint32_t>(q);
}

// 0..5: +x, -x, +y, -y, +z, -z by the largest absolute component (ties to the earlier axis).
std::uint32_t normal_bin(const vec3& n) {
  const float ax = std::fabs(n.x), ay = std::fabs(n.y), az = std::fabs(n.z);
  if (ax >= ay && ax >= az) return n.x >= 0.0f ? 0u : 1u;
  if (ay >= az) return n.y >= 0.0f ? 2u : 3u;
  return n.z >= 0.0f ? 4u : 5u;
}

// Key fields from the top: group, moves (the part), emissive, normal bin (3 bits), Morton code
std::uint64_t segment_of(std::uint64_t key) { return key >> kMortonBits; }
std::uint64_t part_of_key(std::uint64_t key) { return key >> (kMortonBits + 4); }
std::uint32_t group_of_key(std::uint64_t key) { return static_cast<std::uint32_t>(key >> (kMortonBits + 5)); }

// The sine of angle(a) + angle(b) for angles in [0, 90] degrees given by their sines; 1 when the sum
// reaches 90 degrees.
float add_cone_angles(float cos_a, float sin_a, float sin_b) {
  if (cos_a <= 0.0f || sin_b >= 1.0f) return 1.0f;
  const float cos_b = std::sqrt(std::max(0.0f, 1.0f - sin_b * sin_b));
  if (cos_a * cos_b - sin_a * sin_b <= 0.0f) return 1.0f;
  return std::min(1.0f, sin_a * cos_b + cos_a * sin_b);
}

}  // namespace

void ClusterTree::build(std::span<const Sample> samples, std::size_t groups) {
  const std::size_t n = samples.size();
  PBGI_ASSERT(n < 0xffffffffu);
  order_.clear();
  nodes_.clear();
  parts_.clear();
  work_subtrees_.clear();
  work_top_.clear();
  if (n == 0) return;

  // Sort keys: (group, moves, emissive, normal bin, Morton code of the position in the bounding box)
  vec3 lo = samples[0].position, hi = lo;
  for (const Sample& s : samples) {
    lo = glm::min(lo, s.position);
    hi = glm::max(hi, s.position);
  }
  const vec3 extent = hi - lo;
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = samples[i];
    PBGI_ASSERT(s.group < groups);
    const std::uint32_t morton = spread_bits(quantise(s.position.x, lo.x, extent.x)) |
                                 (spread_bits(quantise(s.position.y, lo.y, extent.y)) << 1) |
                                 (spread_bits(quantise(s.position.z, lo.z, extent.z)) << 2);
    const bool emissive = s.emission.x > 0.0f || s.emission.y > 0.0f || s.emission.z > 0.0f;
    key[i] = (static_cast<std::uint64_t>(s.group) << (kMortonBits + 5)) |
             (static_cast<std::uint64_t>(s.moves != 0) << (kMortonBits + 4)) |
             (static_cast<std::uint64_t>(emissive) << (kMortonBits + 3)) |
             (static_cast<std::uint64_t>(normal_bin(s.normal)) << kMortonBits) | morton;
  }
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<std::uint32_t>(i);
  std::sort(order_.begin(), order_.end(),
            [&](std::uint32_t x, std::uint32_t y) { return key[x] != key[y] ? key[x] < key[y] : x < y; });

  sorted_key_.resize(n);
  for (std::size_t k = 0; k < n; ++k) sorted_key_[k] = key[order_[k]];
  nodes_.reserve(n / 2 + 16);
  build_range(0, static_cast<std::uint32_t>(n), false);
  sorted_key_ = {};
  // Each part's subtree ends after its last node, the leaf at the end of its right spine
  for (Part& part : parts_) part.node_end = subtree_end(part.root);
  // The work shares: from the root down, a node of more than n / kWorkShares samples is split
  const std::uint32_t share = std::max<std::uint32_t>(kLeafSize, static_cast<std::uint32_t>(n / kWorkShares));
  std::vector<std::uint32_t> stack{0};
  while (!stack.empty()) {
    const std::uint32_t i = stack.back();
    stack.pop_back();
    const ClusterNode& node = nodes_[i];
    if (node.leaf() || node.count <= share) {
      work_subtrees_.push_back({i, subtree_end(i), node.first, node.count});
    } else {
      work_top_.push_back(i);
      stack.push_back(node.child[1]);
      stack.push_back(node.child[0]);
    }
  }

  refit(samples);
}

std::uint32_t ClusterTree::subtree_end(std::uint32_t i) const {
  while (!nodes_[i].leaf()) i = nodes_[i].child[1];
  return i + 1;
}

std::uint32_t ClusterTree::build_range(std::uint32_t first, std::uint32_t last, bool in_part) {
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(ClusterNode{});
  const std::uint64_t first_key = sorted_key_[first], last_key = sorted_key_[last - 1];
  // The highest node within one part is its root (pre-order: parts come in key order)
  const bool one_part = part_of_key(first_key) == part_of_key(last_key);
  if (one_part && !in_part) parts_.push_back({index, group_of_key(first_key), first, last - first, 0});  // (node_end: build())
  {
    ClusterNode& node = nodes_[index];
    node.first = first;
    node.count = last - first;
    node.emissive = ((first_key | last_key) >> (kMortonBits + 3)) & 1;
  }
  const bool one_segment = segment_of(first_key) == segment_of(last_key);
  if (one_segment && last - first <= kLeafSize) return index;

  // Split at the segment boundary nearest the middle, else at the highest differing Morton bit
  // (an octree cell boundary, so nodes stay spatially compact), else in the middle
  const std::uint32_t middle = first + (last - first) / 2;
  std::uint32_t split = 0;
  if (!one_segment) {
    // Group boundaries first, so that every group ends up in one subtree, then the boundary of
    // a group's static and moving parts, so that each part does too
    const bool one_group = group_of_key(first_key) == group_of_key(last_key);
    const int field = !one_group ? kMortonBits + 5 : !one_part ? kMortonBits + 4 : kMortonBits;  // key >> field
    std::uint32_t best_distance = 0xffffffffu;
    for (std::uint32_t k = first + 1; k < last; ++k) {
      const bool boundary = (sorted_key_[k] >> field) != (sorted_key_[k - 1] >> field);
      if (!boundary) continue;
      const std::uint32_t distance = k > middle ? k - middle : middle - k;
      if (distance < best_distance) {
        best_distance = distance;
        split = k;
      }
    }
  } else if (first_key == last_key) {
    split = middle;
  } else {
    // The first key with the highest differing bit set: keys are sorted, so binary search
    const std::uint64_t bit = std::uint64_t{1} << (63 - __builtin_clzll(first_key ^ last_key));
    std::uint32_t lo = first + 1, hi = last - 1;
    while (lo < hi) {
      const std::uint32_t mid = lo + (hi - lo) / 2;
      if (sorted_key_[mid] & bit) hi = mid;
      else lo = mid + 1;
    }
    split = lo;
  }
  PBGI_ASSERT(split > first && split < last);
  const std::uint32_t left = build_range(first, split, one_part);
  const std::uint32_t right = build_range(split, last, one_part);
  nodes_[index].child[0] = left;
  nodes_[index].child[1] = right;
  return index;
}

void ClusterTree::refit(std::span<const Sample> samples, std::span<const std::uint8_t> changed_parts,
                        ThreadPool* pool) {
  PBGI_ASSERT(samples.size() == order_.size());
  PBGI_ASSERT(changed_parts.empty() || (changed_parts.size() == parts_.size() && normal_sum_.size() == nodes_.size()));
  normal_sum_.resize(nodes_.size());
  for_each_bottom_up(
      changed_parts, pool, [](std::size_t) {}, [&](std::size_t i) { refit_node(samples, i); });
}

// Node i's geometry from its members (a leaf) or its children (already refit)
void ClusterTree::refit_node(std::span<const Sample> samples, std::size_t i) {
  std::vector<vec3>& normal_sum = normal_sum_;
  ClusterNode& node = nodes_[i];
  vec3 weighted{0.0f}, sum_n{0.0f};
  float a = 0.0f;
  if (node.leaf()) {
    vec3 plain{0.0f};
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const Sample& s = samples[order_[k]];
      const float aj = s.area / 3.14159265358979323846f;
      a += aj;
      weighted += aj * s.position;
      plain += s.position;
      sum_n += aj * s.normal;
    }
    node.centre = a > 0.0f ? weighted / a : plain / static_cast<float>(node.count);
  } else {
    const ClusterNode& c0 = nodes_[node.child[0]];
    const ClusterNode& c1 = nodes_[node.child[1]];
    a = c0.a + c1.a;
    sum_n = normal_sum[node.child[0]] + normal_sum[node.child[1]];
    if (a > 0.0f) {
      node.centre = (c0.a * c0.centre + c1.a * c1.centre) / a;
    } else {
      node.centre = (static_cast<float>(c0.count) * c0.centre + static_cast<float>(c1.count) * c1.centre) /
                    static_cast<float>(node.count);
    }
  }
  node.a = a;
  normal_sum[i] = sum_n;
  const float length = std::sqrt(glm::dot(sum_n, sum_n));
  // Normals that (nearly) cancel give no usable direction: the cone is "90 degrees or more"
  const bool has_direction = length > 1e-6f * std::max(a, 1e-30f);
  node.normal = has_direction ? sum_n / length : vec3(0, 0, 1);

  float radius = 0.0f, cone_sin = has_direction ? 0.0f : 1.0f, thickness = 0.0f;
  if (node.leaf()) {
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      const Sample& s = samples[order_[k]];
      const vec3 d = s.position - node.centre;
      radius = std::max(radius, std::sqrt(glm::dot(d, d)) + std::sqrt(s.area / 3.14159265358979323846f));
      thickness = std::max(thickness, std::fabs(glm::dot(d, node.normal)));
      const float c = glm::dot(s.normal, node.normal);
      cone_sin = std::max(cone_sin, c <= 0.0f ? 1.0f : std::sqrt(std::max(0.0f, 1.0f - c * c)));
    }
  } else {
    for (std::uint32_t child : node.child) {
      const ClusterNode& c = nodes_[child];
      const vec3 d = c.centre - node.centre;
      radius = std::max(radius, std::sqrt(glm::dot(d, d)) + c.radius);
      const float cos_d = glm::dot(c.normal, node.normal);
      const float sin_d = std::sqrt(std::max(0.0f, 1.0f - cos_d * cos_d));
      cone_sin = std::max(cone_sin, add_cone_angles(cos_d, sin_d, c.cone_sin));
      // The child's slab, tilted by the angle between the normals, seen along this normal
      thickness = std::max(thickness, std::fabs(glm::dot(d, node.normal)) + c.thickness * std::fabs(cos_d) +
                                          c.radius * sin_d);
    }
  }
  vec3 box_lo, box_hi;
  if (node.leaf()) {
    box_lo = box_hi = samples[order_[node.first]].position;
    for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
      box_lo = glm::min(box_lo, samples[order_[k]].position);
      box_hi = glm::max(box_hi, samples[order_[k]].position);
    }
  } else {
    const ClusterNode& c0 = nodes_[node.child[0]];
    const ClusterNode& c1 = nodes_[node.child[1]];
    box_lo = glm::min(c0.box_centre - c0.box_half, c1.box_centre - c1.box_half);
    box_hi = glm::max(c0.box_centre + c0.box_half, c1.box_centre + c1.box_half);
  }
  node.box_centre = (box_lo + box_hi) * 0.5f;
  node.box_half = glm::max(box_hi - node.box_centre, node.box_centre - box_lo);
  node.radius = radius;
  node.thickness = std::min(thickness, radius);
  node.cone_sin = std::min(cone_sin, 1.0f);
}

std::size_t ClusterTree::memory_bytes() const {
  return (order_.capacity() + work_top_.capacity()) * sizeof(std::uint32_t) +
         work_subtrees_.capacity() * sizeof(Subtree) +
         nodes_.capacity() * sizeof(ClusterNode) + parts_.capacity() * sizeof(Part) +
         normal_sum_.capacity() * sizeof(vec3);
}

}  // namespace pbgi::gi
