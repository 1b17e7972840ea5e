// Checks that a cage is something OpenSubdiv refines and Bfr evaluates without surprises, so
// that bad input is one clear InputError ("file:line: problem") instead of a failed refiner,
// a crash or a silently different surface.
//
// Rejected (each names the line of the face or tag):
//  - a face with fewer than 3 vertices, more than kMaxFaceSize, a vertex index out of range or
//    a vertex repeated within the face;
//  - a non-triangle face in a Loop cage;
//  - an edge of exactly two faces that both run it the same way (faces wound against each
//    other): refused rather than flipped, since which face is wrong is a guess;
//  - a crease between two vertices that share no edge, a corner or hole index out of range, a
//    sharpness that is negative or not a number.
// Accepted as OpenSubdiv takes them: edges of three or more faces (non-manifold, as in
// catmark_fan), which OpenSubdiv makes infinitely sharp; vertices no face uses (ignored).
#pragma once

#include "scenes/subdivision/cage.h"

namespace pbgi::scenes::subdivision {

inline constexpr int kMaxFaceSize = 64;

void validate_cage(const Cage& cage);

}  // namespace pbgi::scenes::subdivision
