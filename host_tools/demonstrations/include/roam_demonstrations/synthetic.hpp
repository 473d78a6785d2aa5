// roam_demonstrations/synthetic.hpp — synthetic 2D demonstrations of the motions SEDS-like
// learners cannot represent (the paper's headline claim): motions that first lead AWAY from the
// attractor, and spirals of several turns. Deterministic: the same options give the same bytes
// on every host (own seeded generator, no <random> distributions).
//
// Shapes (the attractor is the origin; demo i starts at the angle i·spacing plus a seeded
// jitter of ±5% of the spacing):
//  * outward (spacing 360°/N by default): from radius 10 straight out to radius 50 (5× the start's distance), along a
//    circle of radius 50 by π/N (half the angle between the demos, so the demos interleave
//    and never cross), then straight back in to the attractor; corners rounded.
//  * spiral (spacing 20° by default: repeated demonstrations of one motion; 360°/N interleaves
//    the spirals' arms 8.3 units apart, which the learner does not follow yet): an Archimedean spiral r = 50·(1 − φ/4π), θ = α_i + φ, φ ∈ [0, 4π]: two full
//    inward turns (4π), counter-clockwise; the N spirals are rotations of one another and do
//    not cross.
// Sampling: `samples` samples at dt = 0.01 s along the path, the speed falling smoothly to
// zero at the end (as in LASA); velocities are forward differences (the last one zero), as
// load_demonstration_csv computes them, so writing the set as CSV and reading it back gives the
// same demonstrations. `noise` adds seeded Gaussian noise (standard deviation, position units)
// to every sample but the last.
#ifndef ROAM_DEMONSTRATIONS_SYNTHETIC_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_SYNTHETIC_HPP_INCLUDED

#include <cstdint>
#include <string>

#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host {

enum class SyntheticShape { outward, spiral };

struct SyntheticOptions {
  SyntheticShape shape = SyntheticShape::outward;
  int demos = 3;         // 1..12
  std::uint64_t seed = 1;
  double noise = 0.0;    // position units, >= 0
  int samples = 400;     // per demonstration, 20..100000
  double spacing_deg = 0;  // degrees between consecutive starts; 0: the shape's default
};

/// "outward" or "spiral"; InputError naming --shape otherwise.
SyntheticShape parse_synthetic_shape(const std::string& text);
const char* to_string(SyntheticShape shape);

/// The demonstrations; InputError for options out of range (naming the option).
DemonstrationSet synthetic_demonstrations(const SyntheticOptions& options);

}  // namespace roam_host

#endif  // ROAM_DEMONSTRATIONS_SYNTHETIC_HPP_INCLUDED
