// roam/scene.hpp — a complete avoidance problem as plain data: initial dynamics, a fixed-capacity
// obstacle set and the avoidance method with its parameters; `evaluate` gives the velocity.
// Host tools fill it from a scene file; firmware from exported tables.
//
// Formulas: docs/algorithm.md §4–§7.
#ifndef ROAM_SCENE_HPP_INCLUDED
#define ROAM_SCENE_HPP_INCLUDED

#include "roam/linear_dynamics.hpp"
#include "roam/modulation_avoider.hpp"
#include "roam/rotational_avoider.hpp"

namespace roam {

enum class Method : std::uint8_t {
  rotation = 0,    ///< ROAM (the default)
  modulation = 1,  ///< classic E D E⁻¹ modulation
  none = 2,        ///< the initial dynamics alone
};

template <typename S, int D, int N>
struct Scene {
  LinearDynamics<S, D> dynamics;
  ObstacleSet<S, D, N> obstacles;
  Method method = Method::rotation;
  RoamParams<S> roam;
};

/// Velocity of the scene at `x`; the convergence dynamics is the initial dynamics.
template <typename S, int D, int N>
inline Result<S, D> evaluate(const Scene<S, D, N>& scene, const VectorArg<S, D>& x) {
  if (!math::all_finite(x)) return fault_result<S, D>(kFaultNonFiniteInput);
  const Vector<S, D> f = scene.dynamics.evaluate(x);
  switch (scene.method) {
    case Method::rotation:
      return rotational_avoid(x, f, f, scene.obstacles, scene.roam);
    case Method::modulation: {
      ModulationParams<S> mp;
      mp.gamma_cutoff = scene.roam.gamma_cutoff;
      return modulation_avoid(x, f, scene.obstacles, mp);
    }
    case Method::none:
    default: {
      Result<S, D> r;
      r.velocity = f;
      if (!math::all_finite(f)) return fault_result<S, D>(kFaultNonFiniteResult);
      return r;
    }
  }
}

}  // namespace roam

#endif  // ROAM_SCENE_HPP_INCLUDED
