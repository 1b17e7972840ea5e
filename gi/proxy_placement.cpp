#include "gi/proxy_placement.h"

#include "core/error.h"

namespace pbgi::gi {
namespace {

// FNV-1a over the indices, continuing from h.
std::uint64_t topology_hash(const scenes::Primitive& p, std::uint64_t h = 1469598103934665603ull) {
  for (std::uint32_t i : p.indices) h = (h ^ i) * 1099511628211ull;
  return h;
}

constexpr float kArtistRatio = -1.0f;  // the cache key's ratio for artist proxies

// The back of a double-sided artist proxy's sample (as place_samples turns render vertices).
Sample back_of(Sample s) {
  s.normal = -s.normal;
  s.bitangent = -s.bitangent;
  return s;
}

}  // namespace

const ProxyCache::Entry& ProxyCache::get(const scenes::Primitive& primitive, float ratio, ThreadPool& pool) {
  const Key key{topology_hash(primitive), primitive.positions.size(), primitive.indices.size(), ratio};
  auto it = entries_.find(key);
  if (it != entries_.end()) return it->second;
  auto mesh = std::make_shared<ProxyMesh>(simplify_proxy(primitive, ratio));
  auto up = std::make_shared<Upsampling>(find_upsampling(primitive.positions, primitive.normals, *mesh, pool));
  ++builds_;
  return entries_.emplace(key, Entry{mesh, up, nullptr}).first->second;
}

const ProxyCache::Entry& ProxyCache::get_artist(const scenes::Primitive& primitive, ThreadPool& pool) {
  const scenes::Primitive& artist = *primitive.artist_proxy;
  const std::uint64_t hash = topology_hash(artist, topology_hash(primitive) ^ artist.positions.size());
  const Key key{hash, primitive.positions.size(), primitive.indices.size(), kArtistRatio};
  auto it = entries_.find(key);
  if (it != entries_.end()) return it->second;
  auto mesh = std::make_shared<ProxyMesh>(artist_proxy_mesh(artist));
  auto up = std::make_shared<Upsampling>(find_upsampling(primitive.positions, primitive.normals, artist.positions, *mesh, pool));
  auto attributes = std::make_shared<Upsampling>(artist_attribute_map(primitive, artist, pool));
  ++builds_;
  return entries_.emplace(key, Entry{mesh, up, attributes}).first->second;
}

SampledScene place_proxy_samples(const scenes::Scene& scene, float ratio, const std::vector<scenes::Light>& lights,
                                 ThreadPool& pool, ProxyCache* cache) {
  PBGI_ASSERT(ratio > 0.0f && ratio <= 1.0f);
  ProxyCache local;
  ProxyCache& proxies = cache ? *cache : local;
  // One sample per render vertex, for the vertex stream.
  SampledScene out = place_samples(scene, 0, lights);
  // Proxies replace the solve set place_samples may have made (cage faces of subdivision
  // surfaces, a subset): solve_samples is rebuilt below from the proxies alone.
  out.solve_samples.clear();
  out.cages.clear();
  out.subset_stride = 1;
  auto proxy = std::make_shared<ProxyScene>();
  // Proxy vertices' samples: the render vertex's, with the proxy's area; fronts, then backs.
  for (std::size_t p = 0; p < out.primitives.size(); ++p) {
    const scenes::Primitive& prim = out.primitives[p];
    // Emitters keep every triangle: decimation must not change an area light's shape or power.
    if (prim.artist_proxy) {
      const ProxyCache::Entry& entry = proxies.get_artist(prim, pool);
      proxy->parts.push_back({entry.mesh, entry.upsampling, static_cast<std::uint32_t>(out.solve_samples.size()), kNoBackSamples});
      const std::vector<Sample> front =
          artist_proxy_samples(prim, *prim.artist_proxy, *entry.attributes, &out.samples[out.first_sample[p]]);
      out.solve_samples.insert(out.solve_samples.end(), front.begin(), front.end());
      continue;
    }
    const scenes::Material& material = scene.materials[prim.material];
    const bool emits = material.emission.x > 0 || material.emission.y > 0 || material.emission.z > 0;
    const float mesh_ratio = emits ? 1.0f : material.proxy_ratio > 0 ? material.proxy_ratio : ratio;
    const ProxyCache::Entry& entry = proxies.get(prim, mesh_ratio, pool);
    ProxyPart part{entry.mesh, entry.upsampling, static_cast<std::uint32_t>(out.solve_samples.size()), kNoBackSamples};
    const std::vector<float> area = proxy_vertex_areas(*entry.mesh, prim.positions);
    for (std::size_t j = 0; j < entry.mesh->vertices.size(); ++j) {
      out.solve_samples.push_back(out.samples[out.first_sample[p] + entry.mesh->vertices[j]]);
      out.solve_samples.back().area = area[j];
    }
    proxy->parts.push_back(part);
  }
  for (std::size_t p = 0; p < out.primitives.size(); ++p) {
    if (out.back_first_sample[p] == kNoBackSamples) continue;
    ProxyPart& part = proxy->parts[p];
    part.back_first = static_cast<std::uint32_t>(out.solve_samples.size());
    for (std::size_t j = 0; j < part.mesh->vertices.size(); ++j) {
      if (out.primitives[p].artist_proxy) {
        out.solve_samples.push_back(back_of(out.solve_samples[part.first + j]));  // the artist's vertex, facing back
        continue;
      }
      out.solve_samples.push_back(out.samples[out.back_first_sample[p] + part.mesh->vertices[j]]);
      out.solve_samples.back().area = out.solve_samples[part.first + j].area;
    }
  }
  out.solve_samples.insert(out.solve_samples.end(), out.samples.begin() + static_cast<std::ptrdiff_t>(out.light_sample_begin),
                           out.samples.end());
  out.proxy = std::move(proxy);
  return out;
}

std::vector<SampleIrradiance> upsample_to_vertices(const SampledScene& sampled, std::span<const SampleIrradiance> solved) {
  PBGI_ASSERT(sampled.proxy && solved.size() == sampled.solve_samples.size());
  std::vector<SampleIrradiance> out(sampled.samples.size(), SampleIrradiance{});
  for (std::size_t p = 0; p < sampled.primitives.size(); ++p) {
    const ProxyPart& part = sampled.proxy->parts[p];
    if (part.mesh->indices.empty()) continue;
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t render_first = side == 0 ? sampled.first_sample[p] : sampled.back_first_sample[p];
      const std::uint32_t proxy_first = side == 0 ? part.first : part.back_first;
      if (render_first == kNoBackSamples) continue;
      for (std::size_t v = 0; v < sampled.primitives[p].positions.size(); ++v)
        out[render_first + v] = upsampled(*part.upsampling, *part.mesh, v, sampled.samples[render_first + v],
                                          &sampled.solve_samples[proxy_first], &solved[proxy_first]);
    }
  }
  return out;
}

}  // namespace pbgi::gi
