// roam/learned_model.hpp — evaluation of a learned K-Means cluster model (the paper's motion
// learning), from plain tables: the same code runs on the host (tables in vectors, read from a
// model file) and on a microcontroller (tables exported as constexpr arrays).
//
// The model works in normalized coordinates x̂ = (x − mean) ⊘ scale. Its clusters have centers
// c_k; the region of cluster k is its Voronoi cell cut by the ball ‖x̂ − c_k‖ ≤ region_radius.
// Clusters form a tree toward the root, the cluster holding the attractor. At x̂ in cell k:
//   1. reference dynamics  ĉ = (a_k − x̂)/‖a_k − x̂‖, a_k the cluster's local attractor: the
//      global attractor for the root, else a point just across the face shared with the parent;
//   2. learned direction   f̂ = ĉ turned by the regressed deviation θ_k(x̂) (an RBF SVR), clipped
//      at max_deviation (< π/2); in 3D and up θ is a tangent vector in the basis of ĉ;
//   3. transitions         ROAM with the cell as an inverted obstacle whose parent face is
//      transparent: Γ = (R(u)/‖x̂ − c_k‖)^gamma_power, R(u) the distance from c_k to the cell
//      boundary (parent face excluded) along u = (x̂ − c_k)/‖x̂ − c_k‖;
//   4. faces               near the face between a child c and its parent p both cells head
//      for g = unit(ĉ_c + ĉ_p + κ f̂_c) (κ ≤ 2 keeps g within π/2 of ĉ_c and ĉ_p and crossing
//      the face): the parent's convergence direction turns to g toward the face, the child's
//      output turns to g toward it, over C¹ bands. g crosses from c into p, so the
//      field is continuous there and the motion crosses only that way. At a wall (a face
//      between cells that are not parent and child) ROAM's output is ĉ, into the cell on each
//      side; both sides turn to w = the wall-parallel part of ĉ_k + ĉ_j, made unit — tangent
//      to the wall, the same from both sides — wherever w leads toward both local attractors
//      (gated C¹; where the two lead opposite ways along the wall a continuous field would
//      need a zero, and the wall stays a separatrix: docs/algorithm.md §6.12).
//   5. speed               the RBF SVRs of the demonstrated speed of the cells near x̂, blended
//      (continuous everywhere), clamped to [min, max] and faded to zero within fade_radius of
//      the attractor.
// Because a_k lies inside every non-parent half-space of the convex cell, the motion leaves a
// cell only through its parent face and never comes back; and with every output within π/2 of
// ĉ and a speed bounded below, the distance to a_k decreases strictly in every cell: every
// start converges.
// Outside every region the direction turns from the border's value to the nearest center (over
// shell_width), so the motion returns into the regions.
// Velocities come out in physical units: v = speed · normalize(scale ⊙ direction).
//
// Formulas: docs/algorithm.md §6 (§6.10 the faces, §6.12 what is continuous where; §10.2 for
// where it departs from the reference).
#ifndef ROAM_LEARNED_MODEL_HPP_INCLUDED
#define ROAM_LEARNED_MODEL_HPP_INCLUDED

#include "roam/rotational_avoider.hpp"

namespace roam {

/// Version of the table layout below. Model files and generated headers carry it; bump it on
/// any change of meaning or layout.
constexpr std::uint32_t kModelSchemaVersion = 1;

/// A learned model as plain tables (K clusters, D dimensions). Arrays are row-major; the
/// regressors of cluster k are k·D + o for output o (o < D − 1: deviation, o = D − 1: speed).
template <typename S, int D>
struct LearnedModel {
  std::uint32_t schema_version = kModelSchemaVersion;
  int cluster_count = 0;
  const S* position_mean = nullptr;    // [D]
  const S* position_scale = nullptr;   // [D], > 0
  const S* attractor = nullptr;        // [D], normalized
  const S* centers = nullptr;          // [K][D], normalized
  const std::int32_t* parent = nullptr;  // [K], −1 for the root
  const S* local_attractor = nullptr;  // [K][D], normalized
  S region_radius = S(1);              // normalized units
  S shell_width = S(1);                // normalized units
  S gamma_power = S(1);
  S max_deviation = S(0.4) * math::pi<S>();
  S min_speed = S(0);                  // physical units per second
  S max_speed = S(0);
  S fade_radius = S(0);                // normalized units
  const std::uint32_t* sv_begin = nullptr;  // [K·D + 1] offsets into the support vectors
  const S* support_vectors = nullptr;       // [total][D], normalized positions
  const S* sv_coefficients = nullptr;       // [total]
  const S* svr_bias = nullptr;              // [K·D]
  const S* svr_gamma = nullptr;             // [K·D], RBF exp(−γ‖x̂ − s‖²)
};

/// One learned evaluation: velocity, the convergence velocity of the same speed (the cell's
/// reference direction, turned to g near its transparent faces like the velocity), and the
/// cluster the position belongs to.
template <typename S, int D>
struct LearnedSample {
  Vector<S, D> velocity = Vector<S, D>::Zero();
  Vector<S, D> convergence = Vector<S, D>::Zero();
  /// velocity = speed · direction and convergence = speed · convergence_direction, the
  /// directions unit vectors (zero at the attractor).
  S speed = S(0);
  Vector<S, D> direction = Vector<S, D>::Zero();
  Vector<S, D> convergence_direction = Vector<S, D>::Zero();
  int cluster = -1;
  std::uint32_t status = kStatusOk;
  bool ok() const { return (status & kFaultMask) == 0; }
};

namespace detail {

template <typename S, int D>
inline Vector<S, D> row(const S* table, int i) {
  return Eigen::Map<const Vector<S, D>>(table + static_cast<std::ptrdiff_t>(i) * D);
}

/// RBF support vector regression, output `o` of cluster `k`.
template <typename S, int D>
inline S svr_value(const LearnedModel<S, D>& m, int k, int o, const Vector<S, D>& xn) {
  const int idx = k * D + o;
  const std::uint32_t first = m.sv_begin[idx];
  return math::rbf_sum<S, D>(m.svr_bias[idx], math::sqrt(m.svr_gamma[idx]), xn,
                             m.support_vectors + static_cast<std::ptrdiff_t>(first) * D,
                             m.sv_coefficients + first, m.sv_begin[idx + 1] - first);
}

/// The cell of cluster k as an inverted obstacle at xn (parent face transparent).
///   Γ       (R(u)/ρ)^gamma_power, R(u) the distance from the center to the nearest
///           non-parent face (or the ball) along u = (xn − c)/ρ, ρ = ‖xn − c‖.
///   normal  the paper's: project xn outside, x̌ = c + u R(u)²/ρ; the faces x̌ lies beyond
///           (the ball included, the parent face not) weigh max(distance beyond, 0); their outward
///           normals are summed in directional space around u (= −r) and flipped into the cell.
///   r       toward the center (the cell's reference point).
/// (rho = ‖xn − c_k‖, which the caller has already.)
template <typename S, int D>
inline Surface<S, D> cell_surface(const LearnedModel<S, D>& m, int k, const Vector<S, D>& xn, S rho) {
  const Vector<S, D> c = row<S, D>(m.centers, k);
  const Vector<S, D> rel = xn - c;
  Surface<S, D> s;
  if (!(rho > S(0))) {  // at the center: as far from every wall as it gets
    s.gamma = gamma_max<S>();
    s.normal = Vector<S, D>::Unit(0);
    s.reference_direction = Vector<S, D>::Unit(0);
    return s;
  }
  const Vector<S, D> u = math::divide(rel, rho);
  // The ray meets the mid-plane toward c_j at t = ½‖c_j − c‖² / (u·(c_j − c)). The nearest
  // face is found by cross-multiplying (no division, no overflow as u·(c_j − c) → 0), then
  // divided once.
  S reach_num = m.region_radius, reach_den = S(1);
  for (int j = 0; j < m.cluster_count; ++j) {
    if (j == k || j == m.parent[k]) continue;
    const Vector<S, D> to_j = row<S, D>(m.centers, j) - c;
    const S along = u.dot(to_j);  // = cos · ‖c_j − c‖
    if (!(along > S(0))) continue;
    const S half_sq = S(0.5) * to_j.squaredNorm();
    if (half_sq * reach_den < reach_num * along) {
      reach_num = half_sq;
      reach_den = along;
    }
  }
  const S reach = reach_num / reach_den;
  const S reach_ratio = reach / rho;  // once (a fixed-point division is not folded twice)
  s.gamma = math::pow_capped(reach_ratio, m.gamma_power);  // capped near the center: far from every wall
  s.reference_direction = -u;

  // Normal: faces beyond which the projected point lies, weighted by how far beyond.
  const S projected = reach * reach_ratio;  // ‖x̌ − c‖
  Vector<S, D> tangent = Vector<S, D>::Zero();
  S total = math::max(projected - m.region_radius, S(0));  // the ball, normal u (log = 0)
  for (int j = 0; j < m.cluster_count; ++j) {
    if (j == k || j == m.parent[k]) continue;
    const Vector<S, D> to_j = row<S, D>(m.centers, j) - c;
    // A face the ray from the center points away from (u · to_j ≤ 0) is never beyond x̌ (its
    // signed distance below is ≤ −‖to_j‖/2): no root and no division for it.
    if (!(u.dot(to_j) > S(0))) continue;
    const S dist = math::norm(to_j);
    if (!(dist > S(0))) continue;
    const Vector<S, D> n_j = math::divide(to_j, dist);
    const S beyond = projected * u.dot(n_j) - S(0.5) * dist;  // signed distance of x̌ to the plane
    if (!(beyond > S(0))) continue;
    tangent += beyond * log_map(u, n_j);
    total += beyond;
  }
  Vector<S, D> outward = u;
  if (total > S(0)) {
    Vector<S, D> t = math::divide(tangent, total);
    if constexpr (is_fixed_point_v<S>) {
      // One face barely beyond x̌ (beyond a few LSB): its few-LSB sum over a few-LSB total is
      // no longer tangent at u (measured: u·t = 0.02), and exp_map of it no unit vector (the
      // normal 2% long, and the field's speed with it). Projected back onto the tangent plane.
      t -= u.dot(t) * u;
    }
    outward = exp_map(u, t);
  }
  s.normal = -outward;  // into the free interior of the cell
  return s;
}

template <typename S, int D>
inline Surface<S, D> cell_surface(const LearnedModel<S, D>& m, int k, const Vector<S, D>& xn) {
  return cell_surface(m, k, xn, math::norm(Vector<S, D>(xn - row<S, D>(m.centers, k))));
}

/// Whether every axis has the same position scale (what the learner writes: docs/algorithm.md
/// §6.1): a direction is then the same in the model's frame and the world's.
template <typename S, int D>
inline bool one_scale(const LearnedModel<S, D>& m) {
  for (int i = 1; i < D; ++i) {
    if (!(m.position_scale[i] == m.position_scale[0])) return false;
  }
  return true;
}

/// The world direction of the model-frame unit direction d: d itself for one scale
/// (`one` = one_scale(m)), else d ⊙ scale made unit again.
template <typename S, int D>
inline Vector<S, D> to_physical_direction(const LearnedModel<S, D>& m, const Vector<S, D>& d, bool one) {
  if (one) return d;
  const Vector<S, D> v = d.cwiseProduct(Eigen::Map<const Vector<S, D>>(m.position_scale));
  const S n = math::norm(v);
  return n > S(0) ? math::divide(v, n) : Vector<S, D>::Zero();
}

/// Depth of the transition at a face, as a fraction of half the distance between the two
/// centers: on the child's side of its parent face 0.2; on the parent's side (and at walls)
/// 0.08 — less than the 0.1 by which the learner places a local attractor across its face and
/// the 0.1 of slack it keeps from every other face, so that in both bands ĉ_child and ĉ_parent
/// both point across the face toward the parent (face_direction relies on it).
template <typename S>
constexpr S child_side_band() {
  return S(0.2);
}
template <typename S>
constexpr S parent_side_band() {
  return S(0.08);
}
/// Depth of the speed's blend, in R_region² (see face_blend).
template <typename S>
constexpr S speed_band() {
  return S(0.15);
}

/// 1 on a face, falling C¹-smoothly (1 − 3t² + 2t³) to 0 at t = 1, t the distance to the face
/// in band depths. t = (ρ_j² − ρ_k²)/(band · ‖c_j − c_k‖²) is that distance without a root:
/// ρ_j² − ρ_k² = 2 ‖c_j − c_k‖ · (distance of x̂ to the mid-plane).
template <typename S>
inline S face_proximity(S rho_j_sq, S rho_k_sq, S pair_sq, S band) {
  const S span = band * pair_sq;
  const S d = rho_j_sq - rho_k_sq;
  if (!(d < span)) return S(0);
  if (!(d > S(0))) return S(1);
  const S t = d / span;
  return S(1) - t * t * (S(3) - S(2) * t);
}

template <typename S, int D>
inline Vector<S, D> unit_or(const Vector<S, D>& v, const Vector<S, D>& fallback) {
  const S n = math::norm(v);
  return n > S(0) ? math::unit(v, n) : fallback;
}

/// The reference direction of cluster j at xn: toward its local attractor (at the local
/// attractor itself, from its center toward its parent's; zero at the global attractor).
// Out of line: called for the cell, each child near its face and the parent (one copy of the
// code instead of three on a microcontroller).
template <typename S, int D>
ROAM_DETAIL_OUT_OF_LINE Vector<S, D> reference_direction(const LearnedModel<S, D>& m, int j,
                                                         const Vector<S, D>& xn) {
  Vector<S, D> c_dir = row<S, D>(m.local_attractor, j) - xn;
  S c_norm = math::norm(c_dir);
  if (!(c_norm > S(0))) {
    if (m.parent[j] < 0) return Vector<S, D>::Zero();
    c_dir = row<S, D>(m.centers, m.parent[j]) - row<S, D>(m.centers, j);
    c_norm = math::norm(c_dir);
  }
  return math::unit(c_dir, c_norm);
}

/// Cluster j's learned direction at xn: ĉ_j turned by its clipped, regressed deviation.
template <typename S, int D>
inline Vector<S, D> learned_direction(const LearnedModel<S, D>& m, int j, const Vector<S, D>& xn,
                                      const Vector<S, D>& c_hat) {
  if constexpr (D == 2) {
    const S th = math::clamp(svr_value(m, j, 0, xn), -m.max_deviation, m.max_deviation);
    return rotate_by(c_hat, th);
  } else {
    const Matrix<S, D> basis = orthogonal_basis(c_hat);
    Vector<S, D> tangent = Vector<S, D>::Zero();
    for (int o = 0; o < D - 1; ++o) tangent += svr_value(m, j, o, xn) * basis.col(o + 1);
    const S tn = math::norm(tangent);
    if (tn > m.max_deviation) tangent *= m.max_deviation / tn;
    return exp_map(c_hat, tangent);
  }
}

/// The direction both sides of the face between child c and parent p head for:
/// g = unit(b + κ f̂_c), b = ĉ_c + ĉ_p, f̂_c the child's learned direction, κ ≤ 2 the largest
/// that keeps g·v ≥ ½ b·v for v = ĉ_c, ĉ_p and the face normal n (c → p). In both bands b·v > 0
/// for all three (section 6.10 of docs/algorithm.md), so g stays within π/2 of both reference
/// directions and crosses the face from c into p; κ depends continuously on x.
template <typename S, int D>
inline Vector<S, D> face_direction(const LearnedModel<S, D>& m, int c,
                                   const Vector<S, D>& c_hat_child, const Vector<S, D>& c_hat_parent,
                                   const Vector<S, D>& f_hat_child) {
  const Vector<S, D> b = c_hat_child + c_hat_parent;
  const Vector<S, D> n = row<S, D>(m.centers, m.parent[c]) - row<S, D>(m.centers, c);
  S kappa = S(2);
  const auto limit = [&](const Vector<S, D>& v) {
    const S fv = f_hat_child.dot(v);
    const S half = S(0.5) * b.dot(v);
    // Compared before dividing: the quotient is then below κ ≤ 2 (no fixed-point overflow).
    if (fv < S(0) && half < kappa * -fv) kappa = half / -fv;
  };
  limit(c_hat_child);
  limit(c_hat_parent);
  limit(unit_or(n, c_hat_child));
  return unit_or(Vector<S, D>(b + math::max(kappa, S(0)) * f_hat_child), c_hat_child);
}

/// Share of a wall's direction w that a cell takes: 1 where w · ĉ ≥ 1/4 for both cells' ĉ,
/// falling C¹ to 0 where w is perpendicular to one of them (docs/algorithm.md §6.10). A power of
/// two: the ramp is an exact multiplication. (With 1/8 the steeper ramp took Q16.16's rounding
/// of ĉ to 2.1e-3 rad against double on the Angle model; 1/4: 6.3e-4.)
template <typename S>
constexpr S wall_gate_margin() {
  return S(0.25);
}

/// The direction both sides of the wall between cells k and j (not parent and child) head for:
/// w = unit(b − (b·n) n), b = ĉ_k + ĉ_j, n the wall's normal — symmetric in k and j, and
/// tangent to the wall, so that the wall is still never crossed. `gate` is how much of it the
/// cells take: w · ĉ_k and w · ĉ_j both ≥ wall_gate_margin: 1 (w leads toward both local
/// attractors, so blending it keeps the output within π/2 of ĉ); either ≤ 0: 0 (the two lead
/// opposite ways along the wall; the wall stays a separatrix); C¹ between.
// Out of line: called for each wall near xn (one copy of the code on a microcontroller).
template <typename S, int D>
ROAM_DETAIL_OUT_OF_LINE Vector<S, D> wall_direction(const LearnedModel<S, D>& m, int k, int j,
                                                    const Vector<S, D>& c_hat_k,
                                                    const Vector<S, D>& c_hat_j, S* gate) {
  *gate = S(0);
  const Vector<S, D> between = row<S, D>(m.centers, j) - row<S, D>(m.centers, k);
  const S dist_sq = between.squaredNorm();
  if (!(dist_sq > S(0))) return c_hat_k;
  const Vector<S, D> b = c_hat_k + c_hat_j;
  // (b·n) n with n = between/‖between‖, by one division and no root.
  const Vector<S, D> along = b - (b.dot(between) / dist_sq) * between;
  const S len = math::norm(along);
  if (!(len > S(0))) return c_hat_k;
  const Vector<S, D> w = math::unit(along, len);
  const S least = math::min(w.dot(c_hat_k), w.dot(c_hat_j));
  if (!(least > S(0))) return w;
  const S t = math::min(S(1), least * (S(1) / wall_gate_margin<S>()));
  *gate = t * t * (S(3) - S(2) * t);
  return w;
}

/// How the faces of the cell around xn share out the direction near them (docs/algorithm.md
/// §6.10): every face j has a proximity a_j (1 on it, 0 beyond the band); the
/// weight of "near face j only" is a_j Π_{u≠j} (1 − a_u), of "near no face" Π (1 − a_u).
/// Toward a child c the direction goes to g_c = face_direction(c), toward the parent to
/// g_p = face_direction(k) — the same value from both sides of the face — and at a wall to
/// w = wall_direction(k, j) as far as its gate allows (the rest of the wall's share stays with
/// the cell's own direction, ĉ_k on the wall).
template <typename S, int D>
struct FaceBlend {
  S none = S(1);     // near no face
  S child = S(0);    // near one child face
  S parent = S(0);   // near the parent face
  S wall = S(0);     // near one wall
  S wall_turned = S(0);                           // the part of `wall` that turns to w (gate ·)
  Vector<S, D> wall_sum = Vector<S, D>::Zero();   // Σ weight · gate · w
  Vector<S, D> child_sum = Vector<S, D>::Zero();  // Σ weight · g_c
  S speed_sum = S(0), speed_weight = S(1);        // the blended speed's Σ a_j s_j and Σ a_j
  S total() const { return none + child + parent + wall; }
};

/// One pass over the other cells: the face shares and the blended speed. The speed weights
/// a_j come from ρ_j² − ρ_k² on the one scale R_region² (ρ_k the nearest; a per-pair scale would
/// make them jump where the nearest center changes), so Σ_j a_j s_j / Σ_j a_j (a_k = 1) is
/// continuous everywhere.
template <typename S, int D>
inline FaceBlend<S, D> face_blend(const LearnedModel<S, D>& m, int k, const Vector<S, D>& xn,
                                  S rho_k_sq, const Vector<S, D>& c_hat) {
  FaceBlend<S, D> b;
  const Vector<S, D> ck = row<S, D>(m.centers, k);
  b.speed_sum = math::clamp(svr_value(m, k, D - 1, xn), m.min_speed, m.max_speed);
  const S speed_scale_sq = m.region_radius * m.region_radius;
  for (int j = 0; j < m.cluster_count; ++j) {
    if (j == k) continue;
    const Vector<S, D> cj = row<S, D>(m.centers, j);
    const S rho_j_sq = (xn - cj).squaredNorm();
    const S as = face_proximity(rho_j_sq, rho_k_sq, speed_scale_sq, speed_band<S>());
    if (as > S(0)) {
      b.speed_sum += as * math::clamp(svr_value(m, j, D - 1, xn), m.min_speed, m.max_speed);
      b.speed_weight += as;
    }
    const bool is_parent = j == m.parent[k];
    const S band = is_parent ? child_side_band<S>() : parent_side_band<S>();
    const S a = face_proximity(rho_j_sq, rho_k_sq, (cj - ck).squaredNorm(), band);
    if (!(a > S(0))) continue;
    const S keep = S(1) - a, fresh = b.none * a;
    b.child *= keep;
    b.parent *= keep;
    b.wall *= keep;
    b.wall_turned *= keep;
    b.wall_sum *= keep;
    b.child_sum *= keep;
    if (is_parent) {
      b.parent += fresh;
    } else if (m.parent[j] == k) {
      b.child += fresh;
      const Vector<S, D> c_child = reference_direction(m, j, xn);
      b.child_sum += fresh * face_direction(m, j, c_child, c_hat,
                                            learned_direction(m, j, xn, c_child));
    } else {
      b.wall += fresh;
      S gate;
      const Vector<S, D> w = wall_direction(m, k, j, c_hat, reference_direction(m, j, xn), &gate);
      if (gate > S(0)) {
        const S turned = fresh * gate;
        b.wall_turned += turned;
        b.wall_sum += turned * w;
      }
    }
    b.none *= keep;
  }
  return b;
}

}  // namespace detail

/// Checks counts, offsets and values of a model's tables (not their learning quality).
template <typename S, int D>
inline bool model_is_valid(const LearnedModel<S, D>& m) {
  if (m.schema_version != kModelSchemaVersion || m.cluster_count < 1) return false;
  if (!m.position_mean || !m.position_scale || !m.attractor || !m.centers || !m.parent ||
      !m.local_attractor || !m.sv_begin || !m.svr_bias || !m.svr_gamma) {
    return false;
  }
  for (int i = 0; i < D; ++i) {
    if (!(m.position_scale[i] > S(0)) || !math::isfinite(m.position_mean[i])) return false;
  }
  int roots = 0;
  for (int k = 0; k < m.cluster_count; ++k) {
    const int p = m.parent[k];
    if (p < -1 || p >= m.cluster_count || p == k) return false;
    if (p == -1) ++roots;
  }
  if (roots != 1) return false;
  // Every chain of parents must end at the root: a cycle would never reach the attractor.
  for (int k = 0; k < m.cluster_count; ++k) {
    int at = k;
    for (int steps = 0; at != -1; ++steps) {
      if (steps >= m.cluster_count) return false;
      at = m.parent[at];
    }
  }
  if (m.sv_begin[0] != 0) return false;
  for (int i = 0; i < m.cluster_count * D; ++i) {
    if (m.sv_begin[i + 1] < m.sv_begin[i]) return false;
  }
  if (m.sv_begin[m.cluster_count * D] > 0 && (!m.support_vectors || !m.sv_coefficients)) {
    return false;
  }
  return m.region_radius > S(0) && m.shell_width > S(0) && m.gamma_power > S(0) &&
         m.max_deviation > S(0) && m.max_deviation < math::half_pi<S>() &&
         m.min_speed > S(0) && m.max_speed >= m.min_speed && m.fade_radius > S(0);
}

/// The learned velocity at the physical position x.
template <typename S, int D>
inline LearnedSample<S, D> evaluate_learned(const LearnedModel<S, D>& m, const VectorArg<S, D>& x) {
  LearnedSample<S, D> out;
  if (!math::all_finite(x)) {
    out.status = kFaultNonFiniteInput;
    return out;
  }
  const Vector<S, D> from_mean = x - Eigen::Map<const Vector<S, D>>(m.position_mean);
  // One scale: the same quotients from math::divide (fixed point without a divide instruction:
  // one reciprocal for all coefficients), and the world direction is the model frame's.
  const bool one_scale = detail::one_scale(m);
  const Vector<S, D> xn = one_scale
                              ? math::divide(from_mean, m.position_scale[0])
                              : Vector<S, D>(from_mean.cwiseQuotient(Eigen::Map<const Vector<S, D>>(m.position_scale)));
  // Nearest center: the Voronoi cell.
  int k = 0;
  S best = (xn - detail::row<S, D>(m.centers, 0)).squaredNorm();
  for (int j = 1; j < m.cluster_count; ++j) {
    const S d2 = (xn - detail::row<S, D>(m.centers, j)).squaredNorm();
    if (d2 < best) {
      best = d2;
      k = j;
    }
  }
  out.cluster = k;
  const Vector<S, D> from_attractor = xn - detail::row<S, D>(m.attractor, 0);
  const Vector<S, D> c_hat = detail::reference_direction(m, k, xn);
  if (c_hat.isZero(S(0))) return out;  // at the attractor: at rest

  // Near a transparent face both cells head for the same direction (docs/algorithm.md §6.10):
  // toward a child's face the convergence direction turns to g_c, and the output turns to g_p
  // at the parent face.
  const detail::FaceBlend<S, D> fb = detail::face_blend(m, k, xn, best, c_hat);
  S speed = fb.speed_sum / fb.speed_weight;
  // The fade to the attractor; ‖xn − a‖ only where no coordinate of xn − a is fade_radius or more
  // (elsewhere it is at least that: no root for most positions).
  if (math::detail::inside_open_box(from_attractor, m.fade_radius)) {
    const S to_attractor = math::norm(from_attractor);
    if (to_attractor < m.fade_radius) speed *= to_attractor / m.fade_radius;
  }
  const S total = fb.total();
  Vector<S, D> conv = c_hat;
  if (fb.child > S(0)) {
    conv = detail::unit_or(Vector<S, D>((total - fb.child) * c_hat + fb.child_sum), c_hat);
  }

  Vector<S, D> dir, f_hat;
  bool have_f_hat = false;
  // ‖xn − c_k‖ (for float and double exactly √best; fixed point's exact norm): once, for the
  // region's edge here and for the cell's surface below.
  const S rho = math::norm(Vector<S, D>(xn - detail::row<S, D>(m.centers, k)));
  if (rho > m.region_radius) {
    // Outside the regions: from the border's direction toward the center, over the shell —
    // but not near a child face, where both sides must agree on g_c.
    out.status |= kInfoOutsideRegions;
    const Vector<S, D> inward = math::divide(Vector<S, D>(detail::row<S, D>(m.centers, k) - xn), rho);
    S blend = math::min(S(1), (rho - m.region_radius) / m.shell_width);
    if (total > S(0)) blend *= (total - fb.child) / total;
    dir = exp_map(conv, blend * log_map(conv, inward));
  } else {
    f_hat = detail::learned_direction(m, k, xn, c_hat);
    have_f_hat = true;
    RoamParams<S> cell;  // R = π/2: at every wall the output is the convergence direction
    dir = detail::rotated_direction(f_hat, conv, detail::cell_surface(m, k, xn, rho), true, cell,
                                    false);
  }
  // Near the parent face the output turns to g_p, near a wall to w: each the same value as
  // from the cell on the other side (then total ≥ fb.parent + fb.wall_turned > 0).
  Vector<S, D> conv_out = conv;
  if (fb.parent > S(0) || fb.wall_turned > S(0)) {
    Vector<S, D> toward = fb.wall_sum;
    if (fb.parent > S(0)) {
      if (!have_f_hat) f_hat = detail::learned_direction(m, k, xn, c_hat);
      toward += fb.parent * detail::face_direction(
                                m, k, c_hat, detail::reference_direction(m, m.parent[k], xn), f_hat);
    }
    const S rest = math::max(total - fb.parent - fb.wall_turned, S(0));
    dir = detail::unit_or(Vector<S, D>(toward + rest * dir), dir);
    conv_out = detail::unit_or(Vector<S, D>(toward + rest * conv), conv);
  }
  out.speed = speed;
  out.direction = detail::to_physical_direction(m, dir, one_scale);
  out.convergence_direction = detail::to_physical_direction(m, conv_out, one_scale);
  out.velocity = speed * out.direction;
  out.convergence = speed * out.convergence_direction;
  if (!math::all_finite(out.velocity) || !math::all_finite(out.convergence)) {
    LearnedSample<S, D> bad;
    bad.status = kFaultNonFiniteResult;
    return bad;
  }
  return out;
}

/// The learned field with extra obstacles: ROAM with the learned velocity as initial dynamics
/// and the region's reference velocity as convergence dynamics (their speed and directions as
/// the learned sample has them).
template <int Capacity, typename S, int D>
inline Result<S, D> evaluate(const LearnedModel<S, D>& m, ObstacleView<S, D> obstacles,
                             const RoamParams<S>& p, const VectorArg<S, D>& x) {
  const LearnedSample<S, D> l = evaluate_learned(m, x);
  if (!l.ok()) return fault_result<S, D>(l.status);
  SpeedAndDirection<S, D> f, c;
  f.speed = c.speed = l.speed;
  f.direction = l.direction;
  c.direction = l.convergence_direction;
  Result<S, D> r = detail::rotational_avoid_from<Capacity>(x, l.velocity, l.convergence, obstacles, p, &f, &c);
  r.status |= l.status;
  return r;
}

}  // namespace roam

#endif  // ROAM_LEARNED_MODEL_HPP_INCLUDED
