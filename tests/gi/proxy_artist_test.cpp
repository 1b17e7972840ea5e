// Artist proxies (gi/proxy_artist.h) on scenes/artist_proxy: a dense sphere whose GI is solved at
// a hand-made low-poly sphere's 42 vertices (an icosahedron split once; glTF primitive extras
// pbgi_proxy_mesh).
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "gi/proxy_placement.h"
#include "gi/sample_placement.h"
#include "gi/solver.h"
#include "gi_test_util.h"
#include "scenes/gltf_loader.h"

namespace pbgi::gi {
namespace {
using namespace test;

void ignore(const std::string&) {}

scenes::Scene artist_proxy_scene() {
  return scenes::load_gltf_file(PBGI_SOURCE_DIR "/scenes/artist_proxy/artist_proxy.gltf", ignore, {});
}

std::size_t sphere_index(const scenes::Scene& scene) {
  for (std::size_t p = 0; p < scene.primitives.size(); ++p)
    if (scene.primitives[p].artist_proxy) return p;
  FAIL("no primitive has an artist proxy");
  return 0;
}

TEST_CASE("Artist proxy: the sphere's GI samples are the proxy's 42 vertices, placed like the sphere") {
  ThreadPool pool(2);
  const scenes::Scene scene = artist_proxy_scene();
  const std::size_t s = sphere_index(scene);
  const scenes::Primitive& sphere = scene.primitives[s];
  CHECK(sphere.positions.size() > 2000);
  CHECK(sphere.artist_proxy->positions.size() == 42);
  for (const scenes::Primitive& p : scene.primitives) CHECK(p.name != "meshes[6].primitives[0]");  // the proxy is not drawn
  const SampledScene sampled = place_proxy_samples(scene, 1.0f, {}, pool);
  const ProxyPart& part = sampled.proxy->parts[s];
  CHECK(part.mesh->vertices.size() == 42);
  CHECK(part.mesh->indices.size() == 240);
  // The solve has every other primitive's proxy (ratio 1: all its triangles, on its vertices
  // welded by position) and the 42 artist proxy vertices.
  std::size_t others = 0;
  for (std::size_t p = 0; p < scene.primitives.size(); ++p)
    if (p != s) others += sampled.proxy->parts[p].mesh->vertices.size();
  CHECK(sampled.solve_samples.size() == others + 42);
  // Node transform: scale 0.45, at (0, 0.45, 0); the proxy's vertices are on the sphere.
  const float radius = 0.45f;
  float area = 0;
  for (std::size_t j = 0; j < 42; ++j) {
    const Sample& proxy_sample = sampled.solve_samples[part.first + j];
    const vec3 offset = proxy_sample.position - vec3(0, 0.45f, 0);
    CHECK(glm::length(offset) == doctest::Approx(radius).epsilon(1e-5));
    CHECK(glm::dot(glm::normalize(offset), proxy_sample.normal) == doctest::Approx(1.0).epsilon(1e-5));
    // The surface comes from the sphere: its material's reflectance, as its own samples have it
    // (up to the rounding of the barycentric weights' sum).
    const vec3 sphere_reflectance = sampled.samples[sampled.first_sample[s]].reflectance;
    for (int k = 0; k < 3; ++k) CHECK(proxy_sample.reflectance[k] == doctest::Approx(sphere_reflectance[k]).epsilon(1e-6));
    area += proxy_sample.area;
  }
  // The samples' areas add up to the proxy's surface, a little less than the sphere's.
  double surface = 0;
  const scenes::Primitive& artist = *sphere.artist_proxy;
  for (std::size_t t = 0; t < artist.indices.size(); t += 3)
    surface += 0.5 * glm::length(glm::cross(artist.positions[artist.indices[t + 1]] - artist.positions[artist.indices[t]],
                                            artist.positions[artist.indices[t + 2]] - artist.positions[artist.indices[t]]));
  CHECK(area == doctest::Approx(surface).epsilon(1e-5));
  CHECK(surface < 4 * 3.14159265358979 * radius * radius);
  CHECK(surface > 0.9 * 4 * 3.14159265358979 * radius * radius);
}

TEST_CASE("Artist proxy: sphere vertices get the up-sampling of a solve on the proxy, close to GI on the sphere itself") {
  ThreadPool pool(2);
  const scenes::Scene scene = artist_proxy_scene();
  const std::size_t s = sphere_index(scene);
  const scenes::Primitive& sphere = scene.primitives[s];
  const scenes::Primitive& artist = *sphere.artist_proxy;
  const SampledScene sampled = place_proxy_samples(scene, 1.0f, {}, pool);
  const SolveOptions options;
  const std::vector<SampleIrradiance> solved = solve(sampled.solve_samples, options, pool).irradiance;
  const std::vector<SampleIrradiance> up = upsample_to_vertices(sampled, solved);
  // Oracle: the brute-force nearest triangles of the proxy, the same re-orientation.
  ProxyMesh proxy;
  for (std::uint32_t j = 0; j < artist.positions.size(); ++j) proxy.vertices.push_back(j);
  proxy.indices = artist.indices;
  const Upsampling brute = find_upsampling_brute(sphere.positions, sphere.normals, artist.positions, proxy, pool);
  const ProxyPart& part = sampled.proxy->parts[s];
  for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
    const std::uint32_t sample = sampled.first_sample[s] + static_cast<std::uint32_t>(v);
    const SampleIrradiance expected = upsampled(brute, proxy, v, sampled.samples[sample],
                                                &sampled.solve_samples[part.first], &solved[part.first]);
    REQUIRE(std::memcmp(&expected, &up[sample], sizeof(SampleIrradiance)) == 0);
  }
  // Against GI solved on the sphere's own 2 145 vertices (and the same room).
  const SampledScene direct = place_samples(scene, 0, {});
  const std::vector<SampleIrradiance> reference = solve(direct.samples, options, pool).irradiance;
  double err = 0, norm = 0;
  for (std::size_t v = 0; v < sphere.positions.size(); ++v) {
    const std::size_t i = sampled.first_sample[s] + v;
    for (int k = 0; k < 3; ++k) {
      const vec3 d = up[i].ir[k] - reference[i].ir[k];
      err += glm::dot(d, d) * direct.samples[i].area;
      norm += glm::dot(reference[i].ir[k], reference[i].ir[k]) * direct.samples[i].area;
    }
  }
  const double relative_rms = std::sqrt(err / norm);
  MESSAGE("artist proxy: 42 samples for " << sphere.positions.size() << " sphere vertices, relative RMS " << relative_rms);
  CHECK(relative_rms < 0.2);  // measured 0.145: 42 samples for a sphere between a red and a green wall
  CHECK(relative_rms > 0.0);
}

}  // namespace
}  // namespace pbgi::gi
