// roam/modulation_avoider.hpp — classic modulation ẋ = E D E⁻¹ f, the baseline ROAM is compared
// with (Huber et al. 2019/2022).
//
// Per obstacle E = [r, e_1 … e_{D−1}] with e_i an orthonormal basis of the tangent plane of n,
// D = diag(1 − 1/Γ, 1 + 1/Γ, …) (Γ ≤ 1: diag(0, 2, …)). Several obstacles: the directions of
// the modulated velocities are averaged in directional space around f̂ with the importance
// weights, the speed is Σ w_k |ẋ_k|. Moving obstacles as in ROAM (relative velocity).
// Known property of the baseline (the reason for ROAM): where f is parallel to r at the
// surface the modulated velocity vanishes (a spurious attractor). Where E is singular
// (r tangent to the surface, only for odd reference points) E = [n, e_1 …] is used instead.
//
// Formulas: docs/algorithm.md §5.
#ifndef ROAM_MODULATION_AVOIDER_HPP_INCLUDED
#define ROAM_MODULATION_AVOIDER_HPP_INCLUDED

#include "roam/avoidance_weights.hpp"
#include "roam/directional_space.hpp"

#include <Eigen/LU>

namespace roam {

template <typename S>
struct ModulationParams {
  S gamma_cutoff = default_gamma_cutoff<S>();
};

template <int Capacity, typename S, int D>
inline Result<S, D> modulation_avoid(const Vector<S, D>& x, const Vector<S, D>& f,
                                     ObstacleView<S, D> obstacles, const ModulationParams<S>& p) {
  Result<S, D> res;
  detail::CloseObstacles<S, D, Capacity> close;
  detail::RelativeVelocity<S, D> rel;
  if (!detail::start_avoidance(x, f, obstacles, p.gamma_cutoff, &close, &rel, &res)) return res;
  const Vector<S, D>& f_hat = rel.f_hat;

  S speed = S(0);  // Σ w_k |ẋ_k|, accumulated as the directions are formed
  // The direction of the modulated velocity at obstacle k; adds its weighted speed.
  const auto modulated = [&](int k) ROAM_DETAIL_FORCE_INLINE -> Vector<S, D> {
    const Surface<S, D>& s = close.surface[k];
    Matrix<S, D> e = orthogonal_basis(s.normal);
    e.col(0) = s.reference_direction;
    if (!(math::abs(e.determinant()) > S(1e-6))) e.col(0) = s.normal;
    const S inv_gamma = S(1) / s.gamma;
    Vector<S, D> lambda = Vector<S, D>::Constant(S(1) + inv_gamma);
    lambda[0] = S(1) - inv_gamma;
    // E D E⁻¹ f̂ without forming the inverse: solve E y = f̂, scale, map back.
    const Vector<S, D> y = e.partialPivLu().solve(f_hat);
    const Vector<S, D> m = e * lambda.cwiseProduct(y);
    const S mn = m.norm();
    speed += close.weight[k] * mn;
    return mn > S(0) ? math::unit(m, mn) : f_hat;
  };
  const Vector<S, D> out_hat = detail::weighted_direction(f_hat, close, modulated);
  res.velocity = (rel.f_norm * speed) * out_hat + rel.v_obs;
  if (!math::all_finite(res.velocity)) return fault_result<S, D>(kFaultNonFiniteResult);
  return res;
}

template <typename S, int D, int N>
inline Result<S, D> modulation_avoid(const Vector<S, D>& x, const Vector<S, D>& f,
                                     const ObstacleSet<S, D, N>& obstacles,
                                     const ModulationParams<S>& p) {
  return modulation_avoid<N>(x, f, obstacles.view(), p);
}

}  // namespace roam

#endif  // ROAM_MODULATION_AVOIDER_HPP_INCLUDED
