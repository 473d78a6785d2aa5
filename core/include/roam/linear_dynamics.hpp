// roam/linear_dynamics.hpp — the initial dynamics f(x) = −k (x − x_a), optionally speed-limited.
#ifndef ROAM_LINEAR_DYNAMICS_HPP_INCLUDED
#define ROAM_LINEAR_DYNAMICS_HPP_INCLUDED

#include "roam/math.hpp"

namespace roam {

template <typename S, int D>
struct LinearDynamics {
  Vector<S, D> attractor = Vector<S, D>::Zero();
  /// k > 0: the velocity is −k (x − x_a), position units per second.
  S gain = S(1);
  /// Upper bound on |f|, position units per second; 0 (or less) means no limit.
  S max_speed = S(0);

  Vector<S, D> evaluate(const Vector<S, D>& x) const {
    Vector<S, D> v = -gain * (x - attractor);
    if (max_speed > S(0)) {
      const S speed = math::safe_norm(v);
      if (speed > max_speed) v *= max_speed / speed;
    }
    return v;
  }
};

}  // namespace roam

#endif  // ROAM_LINEAR_DYNAMICS_HPP_INCLUDED
