// shade_lanes against shade(): the same bits in every lane (shading/shader_lanes.h).
#include "shading/shader_lanes.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <random>

#include "shading/shader.h"

using namespace pbgi;

namespace {

bool same_bits(float a, float b) { return std::memcmp(&a, &b, sizeof(float)) == 0; }

// A random unit vector
vec3 unit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  for (;;) {
    const vec3 v(g(rng), g(rng), g(rng));
    const float d = glm::dot(v, v);
    if (d > 1e-6f) return glm::normalize(v);
  }
}

}  // namespace

TEST_CASE("Shader lanes: every lane is shade()'s bits in every build the CPU runs, for whole and fractional exponents and partial batches") {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<float> value(-0.2f, 2.0f), colour(0.0f, 1.0f);
  // Exponents: the usual whole ones, 1 and 1024 at the ends, fractional ones and ones outside
  // [1, 1024] (detmath::powf's general path), mixed within a batch
  const float exponents[] = {16.0f, 1.0f, 1024.0f, 64.0f, 5.0f, 2.5f, 0.5f, 1500.0f, 16.0f, 300.0f, 7.0f, 0.0f};
  int lanes_checked = 0, specular_lanes = 0, builds_checked = 0;
  for (int batch = 0; batch < 400; ++batch) {
    const int count = batch % 5 == 4 ? 1 + batch % shading::kShadeLanes : shading::kShadeLanes;
    shading::ShadeLanes in{};
    shading::SurfaceFrame frames[shading::kShadeLanes];
    vec3 views[shading::kShadeLanes], ir[shading::kShadeLanes][3], ic[shading::kShadeLanes];
    shading::ShadingMaterial materials[shading::kShadeLanes];
    for (int l = 0; l < count; ++l) {
      // An orthonormal frame in general position (no zero components), and a view that is
      // often near a reflection vector
      const vec3 n = unit(rng);
      vec3 t;
      do {
        t = unit(rng);
        t = t - n * glm::dot(n, t);
      } while (glm::dot(t, t) < 1e-3f);
      t = glm::normalize(t);
      frames[l] = {t, glm::cross(n, t), n};
      views[l] = unit(rng);
      if (l % 3 == 0) {
        const float* r = shading::kReflection[l % 3];
        views[l] = glm::normalize(t * r[0] + frames[l].bitangent * r[1] + n * r[2] + 0.05f * unit(rng));
      }
      for (int k = 0; k < 3; ++k) ir[l][k] = vec3(value(rng), value(rng), value(rng));
      ic[l] = vec3(value(rng), value(rng), value(rng));
      materials[l].diffuse = vec3(colour(rng), colour(rng), colour(rng));
      materials[l].specular = vec3(colour(rng), colour(rng), colour(rng));
      materials[l].smoothness = exponents[(batch + l) % 12];
      in.tx[l] = t.x, in.ty[l] = t.y, in.tz[l] = t.z;
      in.bx[l] = frames[l].bitangent.x, in.by[l] = frames[l].bitangent.y, in.bz[l] = frames[l].bitangent.z;
      in.nx[l] = n.x, in.ny[l] = n.y, in.nz[l] = n.z;
      in.vx[l] = views[l].x, in.vy[l] = views[l].y, in.vz[l] = views[l].z;
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) in.ir[k][c][l] = ir[l][k][c];
      for (int c = 0; c < 3; ++c) {
        in.ic[c][l] = ic[l][c];
        in.diffuse[c][l] = materials[l].diffuse[c];
        in.specular[c][l] = materials[l].specular[c];
      }
      in.smoothness[l] = materials[l].smoothness;
    }
    // The lanes past `count` hold garbage that must not matter
    for (int l = count; l < shading::kShadeLanes; ++l) in.smoothness[l] = 0.37f, in.vx[l] = std::nanf("");
    vec3 expected[shading::kShadeLanes];
    for (int l = 0; l < count; ++l) expected[l] = shading::shade(frames[l], views[l], ir[l], ic[l], materials[l]);
    for (shading::ShadeBuild build : {shading::ShadeBuild::avx512, shading::ShadeBuild::avx2, shading::ShadeBuild::baseline}) {
      if (shading::pick_shade_build(build) != build) continue;  // (one this CPU does not run)
      float out[3][shading::kShadeLanes];
      shading::shade_lanes(in, count, out, build);
      for (int l = 0; l < count; ++l) {
        for (int c = 0; c < 3; ++c) {
          INFO("build ", static_cast<int>(build), " batch ", batch, " lane ", l, " channel ", c, " smoothness ",
               materials[l].smoothness);
          CHECK(same_bits(out[c][l], expected[l][c]));
        }
      }
      builds_checked += build == shading::ShadeBuild::baseline;
    }
    for (int l = 0; l < count; ++l) {
      ++lanes_checked;
      const vec3 no_specular = materials[l].diffuse * (ir[l][0] * ic[l].x + ir[l][1] * ic[l].y + ir[l][2] * ic[l].z);
      specular_lanes += expected[l] != no_specular;
    }
  }
  // (The draw exercised both branches: lanes lit by a specular lobe and lanes without one)
  CHECK(builds_checked == 400);  // (the baseline runs everywhere)
  CHECK(lanes_checked > 5000);
  CHECK(specular_lanes > lanes_checked / 4);
  CHECK(specular_lanes < lanes_checked);
}
