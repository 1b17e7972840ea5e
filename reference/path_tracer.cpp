#include "reference/path_tracer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "gi/light_samples.h"
#include "reference/camera_rays.h"
#include "reference/emitters.h"
#include "reference/punctual_lights.h"
#include "reference/random.h"
#include "reference/ray_scene.h"
#include "reference/surface.h"

namespace pbgi::reference {
namespace {

constexpr float kInvPi = 0.318309886183790671538f;
constexpr float kFar = 3.0e38f;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

float max_component(const vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
bool is_black(const vec3& v) { return !(v.x > 0.0f || v.y > 0.0f || v.z > 0.0f); }

// Power heuristic with exponent 2 (Veach 1997, eq. 9.13), for one sample of each strategy.
float power_heuristic(float pdf, float other_pdf) {
  const float a = pdf * pdf, b = other_pdf * other_pdf;
  return a + b > 0.0f ? a / (a + b) : 0.0f;
}

// Malley's method: a uniform point on the unit disk (rejection from its square), lifted to
// the hemisphere about n, is cosine-distributed. Frame: Duff et al. 2017's branchless basis.
vec3 cosine_direction(const vec3& n, PathRandom& random) {
  float x, y;
  do {
    x = 2.0f * random.uniform() - 1.0f;
    y = 2.0f * random.uniform() - 1.0f;
  } while (x * x + y * y >= 1.0f);
  const float z = std::sqrt(std::max(0.0f, 1.0f - x * x - y * y));
  const float sign = n.z >= 0.0f ? 1.0f : -1.0f;
  const float a = -1.0f / (sign + n.z);
  const float b = n.x * n.y * a;
  const vec3 t(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const vec3 u(b, sign + n.y * n.y * a, -n.y);
  return t * x + u * y + n * z;
}

// The density of cosine_direction's directions, 0 for those it would not continue along.
float lambert_pdf(const vec3& w, const SurfacePoint& s) {
  const float cos_shading = glm::dot(w, s.shading);
  return cos_shading > 0.0f && glm::dot(w, s.geometric) > 0.0f ? cos_shading * kInvPi : 0.0f;
}

struct Tracer {
  const RayScene& rays;
  const Emitters& emitters;
  const std::vector<scenes::Light>& lights;
  bool light_only;

  // One emissive triangle's light at s, weighted against the lobe's sampling.
  vec3 sample_emitter(const SurfacePoint& s, const vec3& origin, PathRandom& random, std::uint64_t& traced) const {
    const Emitters::Choice choice = emitters.choose(random.uniform());
    const float u1 = random.uniform(), u2 = random.uniform();
    float b[3];
    uniform_triangle_point(u1, u2, b);
    const scenes::Primitive& prim = rays.scene().primitives[choice.primitive];
    const scenes::Material& m = rays.scene().materials[prim.material];
    const std::uint32_t* v = &prim.indices[3 * static_cast<std::size_t>(choice.triangle)];
    const vec3 y = prim.positions[v[0]] * b[0] + prim.positions[v[1]] * b[1] + prim.positions[v[2]] * b[2];
    const vec3 to_light = y - s.position;
    const float d2 = glm::dot(to_light, to_light);
    if (!(d2 > 0.0f)) return vec3(0.0f);
    const vec3 w = to_light / std::sqrt(d2);
    const float pdf_lobe = lambert_pdf(w, s);
    if (pdf_lobe == 0.0f) return vec3(0.0f);
    vec3 n = geometric_normal(prim, choice.triangle);
    n /= std::sqrt(glm::dot(n, n));
    float cos_light = -glm::dot(w, n);  // > 0: s sees the emitter's front
    if (m.double_sided) cos_light = std::fabs(cos_light);
    if (!(cos_light > 0.0f)) return vec3(0.0f);
    const vec3 emitted = emission_at(rays, choice.primitive, choice.triangle, b);
    if (is_black(emitted)) return vec3(0.0f);
    const float pdf_area = emitters.pdf_area(m);
    Ray shadow{origin, y - origin, 0.0f, kShadowEnd};
    ++traced;
    if (rays.occluded(shadow)) return vec3(0.0f);
    const float pdf_solid_angle = pdf_area * d2 / cos_light;
    const float weight = power_heuristic(pdf_solid_angle, pdf_lobe);
    // f cos_s / pdf_solid_angle, f = albedo / pi (the caller multiplies by the albedo)
    return emitted * (kInvPi * glm::dot(w, s.shading) * weight / pdf_solid_angle);
  }

  // Every punctual light at s (before the albedo).
  vec3 punctual_light(const SurfacePoint& s, const vec3& origin, std::uint64_t& traced) const {
    vec3 sum(0.0f);
    for (const scenes::Light& light : lights) {
      const PunctualIncidence in = punctual_incidence(light, s.position);
      if (is_black(in.irradiance) || lambert_pdf(in.to_light, s) == 0.0f) continue;
      const float t_far = std::isinf(in.distance) ? kFar : in.distance * kShadowEnd;
      ++traced;
      if (rays.occluded(Ray{origin, in.to_light, 0.0f, t_far})) continue;
      sum += in.irradiance * (kInvPi * glm::dot(in.to_light, s.shading));
    }
    return sum;
  }

  // One path's estimate of the radiance arriving along `ray` (a camera ray).
  vec3 radiance(Ray ray, PathRandom& random, std::uint64_t& traced) const {
    vec3 total(0.0f), throughput(1.0f);
    RayKind kind = RayKind::camera;
    float pdf_lobe = 0.0f;  // density of the direction that made `ray`, for the weight of the emission it meets
    for (int bounce = 0;; ++bounce) {
      // Find the next surface
      ++traced;
      const std::optional<Hit> hit = rays.intersect(ray, kind);
      if (!hit) break;
      const SurfacePoint s = surface_at(rays, *hit, ray.direction);
      if (!s.front && !s.material->double_sided) break;  // the black back of a single-sided surface
      const SurfaceColours colours = colours_at(rays, hit->primitive, hit->triangle, hit->b);
      const bool white = light_only && bounce == 0;
      // Emission met, weighted against next-event estimation's choice of the same point
      if (!white && !is_black(colours.emission)) {
        if (bounce == 0) {
          total += throughput * colours.emission;
        } else {
          const float distance = static_cast<float>(hit->t);  // secondary rays have unit directions
          const float cos_light = -glm::dot(ray.direction, s.geometric);  // (geometric faces the ray)
          const float pdf_light = cos_light > 0.0f ? emitters.pdf_area(*s.material) * distance * distance / cos_light : 0.0f;
          total += throughput * colours.emission * power_heuristic(pdf_lobe, pdf_light);
        }
      }
      const vec3 albedo = white ? vec3(1.0f) : colours.albedo;
      if (is_black(albedo)) break;
      // Next-event estimation: one emissive triangle, every punctual light
      const vec3 origin = rays.offset(s.position, s.geometric);
      vec3 direct = punctual_light(s, origin, traced);
      if (!emitters.empty()) direct += sample_emitter(s, origin, random, traced);
      total += throughput * albedo * direct;
      // Russian roulette
      if (bounce + 1 >= kRouletteFromBounce) {
        const float keep = std::min(0.95f, max_component(throughput * albedo));
        if (!(random.uniform() < keep)) break;
        throughput /= keep;
      }
      // Continue along a cosine-weighted direction: f cos / pdf = albedo
      const vec3 w = cosine_direction(s.shading, random);
      pdf_lobe = lambert_pdf(w, s);
      if (pdf_lobe == 0.0f) break;
      throughput *= albedo;
      ray = Ray{origin, w, 0.0f, kFar};
      kind = RayKind::secondary;
    }
    return total;
  }
};

[[noreturn]] void non_finite(int x, int y, int sample) {
  std::fprintf(stderr, "pbgi: internal error: path tracer: a non-finite radiance at pixel (%d, %d), sample %d\n", x, y, sample);
  std::abort();
}

}  // namespace

Image path_trace(const scenes::Scene& scene, const scenes::Camera& camera, const PathTraceSettings& settings,
                 ThreadPool& pool, PathTraceStats* stats, const PathTraceProgress& progress) {
  PathTraceStats local;
  PathTraceStats& st = stats ? *stats : local;
  st = PathTraceStats{};
  // The lights the renderer uses: the scene's, or the default light if it emits nothing
  std::vector<scenes::Light> lights = scene.lights;
  if (!gi::scene_has_light(scene)) {
    lights.push_back(gi::default_light());
    st.used_default_light = true;
  }
  auto start = std::chrono::steady_clock::now();
  const RayScene rays(scene);
  const Emitters emitters(scene);
  st.emissive_triangles = emitters.size();
  st.build_seconds = seconds_since(start);

  const Tracer tracer{rays, emitters, lights, settings.light_only};
  const CameraRays camera_rays(camera, settings.width, settings.height);
  Image image(settings.width, settings.height);
  // Per-worker ray counts (each worker writes only its own), summed for progress and at the end
  struct alignas(64) Count {
    std::atomic<std::uint64_t> rays{0};
  };
  std::vector<Count> counts(pool.size());
  std::atomic<std::size_t> rows_done{0};
  std::mutex progress_mutex;
  const std::size_t rows = static_cast<std::size_t>(settings.height);
  start = std::chrono::steady_clock::now();
  auto total_rays = [&] {
    std::uint64_t sum = 0;
    for (const Count& c : counts) sum += c.rays.load(std::memory_order_relaxed);
    return sum;
  };
  // Trace each row's pixels, every sample of a pixel in order
  pool.parallel_for(rows, [&](std::size_t row, unsigned worker) {
    const int y = static_cast<int>(row);
    std::uint64_t traced = 0;
    for (int x = 0; x < settings.width; ++x) {
      const std::uint64_t pixel = static_cast<std::uint64_t>(y) * static_cast<std::uint64_t>(settings.width) + static_cast<std::uint64_t>(x);
      const Ray ray = camera_rays.through_pixel_centre(x, y);
      dvec3 sum(0.0);
      for (int s = 0; s < settings.samples_per_pixel; ++s) {
        PathRandom random(pixel, static_cast<std::uint64_t>(s));
        const vec3 l = tracer.radiance(ray, random, traced);
        if (!std::isfinite(l.x) || !std::isfinite(l.y) || !std::isfinite(l.z)) non_finite(x, y, s);
        sum += dvec3(l);
      }
      image.at(x, y) = vec3(sum / static_cast<double>(settings.samples_per_pixel)) * settings.exposure;
    }
    counts[worker].rays.fetch_add(traced, std::memory_order_relaxed);
    const std::size_t done = rows_done.fetch_add(1) + 1;
    if (progress) {
      std::unique_lock<std::mutex> lock(progress_mutex, std::try_to_lock);
      if (lock.owns_lock() || done == rows) {
        if (!lock.owns_lock()) lock.lock();
        progress(done, rows, total_rays(), seconds_since(start));
      }
    }
  });
  st.trace_seconds = seconds_since(start);
  st.rays = total_rays();
  return image;
}

}  // namespace pbgi::reference
