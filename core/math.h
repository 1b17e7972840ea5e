// Vector types used across the project: GLM's, built pure scalar (GLM_FORCE_PURE, see
// core/CMakeLists.txt) so that every operation is a plain IEEE-754 float operation.
//
// Conventions: right-handed world space, metres or the scene's own units (the solver is
// scale-free), colours are linear RGB. Never call glm functions that use transcendental math
// (glm::perspective, glm::pow, glm::sin, ...) in anything that reaches a pixel: use core/detmath.h.
#pragma once

#include <glm/glm.hpp>

namespace pbgi {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using mat3 = glm::mat3;
using mat4 = glm::mat4;
using dvec3 = glm::dvec3;
using ivec2 = glm::ivec2;
}  // namespace pbgi
