// Samples on proxy meshes (Bunnell 2010, slide 36; gi/proxy_mesh.h, gi/proxy_upsampling.h).
//
// Conventions:
//  - Proxy mode is global: every primitive is rendered as it is (no refinement) and gets a proxy
//    at `ratio` (a material's extras.pbgi_proxy_ratio overrides it, scenes/scene.h; emissive
//    materials keep ratio 1, so an area light keeps its shape and power). The
//    SampledScene then has one sample per render vertex, as place_samples(scene, 0, lights)
//    makes them, for the vertex stream; solve_samples holds the proxy vertices' samples (the
//    render vertex's attributes, the proxy's area), fronts of every primitive in order, then
//    backs of double-sided ones, then the lights; SampledScene::proxy says where each part is.
//    After the solve, upsample_to_vertices gives every render vertex (front and back) its values.
//    Proxies take precedence over GI on subdivision cages (scenes::Primitive::cage_gi): in proxy
//    mode a tessellated surface gets a proxy of its tessellation like any mesh.
//  - A primitive with an artist proxy (scenes::Primitive::artist_proxy, gi/proxy_artist.h) uses
//    it instead of a decimation, whatever the ratio; --proxy-ratio 1 then keeps every other mesh
//    whole, and is what the program uses when the file has an artist proxy and no ratio is given. Its samples sit in solve_samples where the decimated proxy's would.
//  - Large flat surfaces keep their few vertices: where vertex interpolation is too coarse, the
//    talk's answer is per-pixel GI (slides 18-19; scenes::Material::per_pixel_gi).
//  - Caching: a ProxyCache keeps each mesh's proxy and up-sampling data by topology (the index
//    buffer and vertex count) and ratio, built from the first pose it sees; later frames of a
//    deforming mesh reuse them, and only the proxy samples' positions and frames are re-read.
//    The program fills its cache from the scene posed at time 0 before the first frame, so a
//    frame rendered alone equals the same frame of a sequence.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <tuple>
#include <vector>

#include "core/thread_pool.h"
#include "gi/proxy_artist.h"
#include "gi/proxy_mesh.h"
#include "gi/proxy_upsampling.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"

namespace pbgi::gi {

struct ProxyPart {
  std::shared_ptr<const ProxyMesh> mesh;
  std::shared_ptr<const Upsampling> upsampling;
  std::uint32_t first = 0;                   // proxy vertex j's sample is solve_samples[first + j]
  std::uint32_t back_first = kNoBackSamples;  // its back sample (double-sided materials)
};

struct ProxyScene {
  std::vector<ProxyPart> parts;  // one per primitive, in the scene's order
};

class ProxyCache {
 public:
  struct Entry {
    std::shared_ptr<const ProxyMesh> mesh;
    std::shared_ptr<const Upsampling> upsampling;
    std::shared_ptr<const Upsampling> attributes;  // artist proxies: artist_attribute_map
  };
  const Entry& get(const scenes::Primitive& primitive, float ratio, ThreadPool& pool);
  // For primitive.artist_proxy (set), keyed by both topologies.
  const Entry& get_artist(const scenes::Primitive& primitive, ThreadPool& pool);
  int builds() const { return builds_; }

 private:
  // index hash, vertices, indices, ratio (-1 for an artist proxy, whose topology is in the hash)
  using Key = std::tuple<std::uint64_t, std::size_t, std::size_t, float>;
  std::map<Key, Entry> entries_;
  int builds_ = 0;
};

// `cache` may be null (nothing kept between calls).
SampledScene place_proxy_samples(const scenes::Scene& scene, float ratio, const std::vector<scenes::Light>& lights,
                                 ThreadPool& pool, ProxyCache* cache = nullptr);

// Every render vertex's three values from the solved proxy samples (one per solve_samples
// entry); light samples' entries are zero.
std::vector<SampleIrradiance> upsample_to_vertices(const SampledScene& sampled, std::span<const SampleIrradiance> solved);

}  // namespace pbgi::gi
