// Last frame's sample placement, kept so that primitives that did not move are not placed again
// (Bunnell 2010, slide 22: "no need to compute all sample attributes each frame").
//
// Conventions:
//  - A primitive is reused when its world-space input is bitwise equal to last frame's (positions,
//    normals, tangents, uvs, colours, indices, material index, group, animated flag), its material reads the same
//    factors and texture images, and the placement splits it into the same n x n as last frame
//    (the spacing is chosen over the whole scene, so a moving primitive can change n elsewhere).
//    Placement is a pure function of exactly these inputs, so a reused primitive's refined mesh
//    and samples are the bits place_samples would compute again: reuse never changes an image
//    (tests/shading/frame_coherence_test.cpp checks it).
//  - Comparisons are of bytes (memcmp), so -0 and +0 differ and equal NaNs match.
//  - Cost: a copy of each primitive's input, refined mesh and front samples (about 2.5 times the
//    memory of the sampled scene), and one comparison of each primitive's input per frame.
#pragma once

#include <cstddef>
#include <vector>

#include "gi/sample.h"
#include "scenes/scene.h"

namespace pbgi::gi {

class PlacementCache {
 public:
  // What the last place_samples call did with this cache.
  std::size_t reused() const { return reused_; }
  std::size_t placed() const { return placed_; }

  // Used by place_samples (gi/sample_placement.cpp). begin() starts a frame: it forgets every
  // entry if the primitive count, the materials or the textures changed. unchanged(p, source) is
  // last frame's entry of primitive p if its input was the same, else null; keep(p, entry)
  // replaces it (only p's entry: pointers to the others stay valid).
  struct Entry {
    scenes::Primitive source;
    float longest = 0;  // longest edge of source
    std::size_t edges = 0;  // unique edges of source
    int splits = 0;
    scenes::Primitive refined;
    std::vector<Sample> samples;  // front samples, areas included
  };
  void begin(const scenes::Scene& scene);
  const Entry* unchanged(std::size_t p, const scenes::Primitive& source) const;
  void keep(std::size_t p, Entry entry);  // also counts one primitive placed afresh
  void count_reused() { ++reused_; }

 private:
  std::vector<Entry> entries_;  // by primitive index; splits == 0: none
  std::vector<scenes::Material> materials_;
  std::vector<scenes::Texture> textures_;
  std::size_t reused_ = 0, placed_ = 0;
};

// Bitwise equality of everything placement reads from a primitive (its name aside).
bool same_placement_input(const scenes::Primitive& a, const scenes::Primitive& b);

}  // namespace pbgi::gi
