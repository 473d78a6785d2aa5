// roam/kinematic_chain.hpp — serial robot arms: forward kinematics of the tool point, the joint
// origins (the links between them), and the position Jacobian.
//
//   roam::PlanarChain<float, 3> arm;                  // three revolute joints in the x-y plane
//   arm.lengths << 0.4f, 0.3f, 0.2f;                  // m
//   roam::Vector<float, 3> q(0.1f, 0.5f, -0.3f);      // rad
//   roam::Vector<float, 2> x = roam::tool_position(arm, q);
//   Eigen::Matrix<float, 2, 3> J = roam::position_jacobian(arm, q);
//
// Two chain types, both at most kMaxJoints joints, both plain data (a generated header or a
// robot file fills them):
//   SerialChain<S, N>  3D chain of revolute and prismatic joints from a table of *standard*
//                      Denavit–Hartenberg parameters: frame k from frame k−1 by
//                      Rz(θ_k) Tz(d_k) Tx(a_k) Rx(α_k), the joint coordinate q_k adding to θ_k
//                      (revolute) or to d_k (prismatic). Joint k turns about (slides along)
//                      z_{k−1}. The base pose maps frame 0 to the world; the tool point is given
//                      in frame N. Task dimension 3.
//   PlanarChain<S, N>  the planar shortcut: N revolute joints about z, link k of length l_k;
//                      joint angles add up (φ_k = base_angle + q_1 + … + q_k). Task dimension 2.
//                      Same results as the equivalent SerialChain (α = d = 0), fewer operations.
// Joint origins (what the link-collision check walks): origin 0 is the base, origin k the end of
// link k; the serial chain adds the tool point as origin N+1 (the tool may sit off the last
// frame's origin), the planar chain's origin N is the tool.
//
// Scalars: float and double for any metric arm; Q16.16 (roam::q16_16) for lengths and
// coordinates within ±100 m — the Jacobian's products of lengths stay far below Q16.16's 32768
// and the resolution (1.5e-5 m) is that of the position. No allocation, no exceptions; a
// non-finite joint coordinate gives non-finite positions, which the solver
// (joint_velocity_solver.hpp) turns into a fault.
//
// Conventions: docs/kinematics.md §1 (DH convention, origins) and §2 (Jacobian).
#ifndef ROAM_KINEMATIC_CHAIN_HPP_INCLUDED
#define ROAM_KINEMATIC_CHAIN_HPP_INCLUDED

#include "roam/math.hpp"

namespace roam {

/// The most joints a chain may have (a 7-axis arm).
constexpr int kMaxJoints = 7;

enum class JointType : std::uint8_t { revolute = 0, prismatic = 1 };

/// One row of a standard DH table. Lengths in m, angles in rad.
template <typename S>
struct DhJoint {
  JointType type = JointType::revolute;
  S a = S(0);      ///< common normal length, along x_k
  S alpha = S(0);  ///< twist about x_k
  S d = S(0);      ///< offset along z_{k−1} (a prismatic joint's q adds to it)
  S theta = S(0);  ///< angle about z_{k−1} at q = 0 (a revolute joint's q adds to it)
};

/// Position and velocity limits in joint coordinates (rad or m, rad/s or m/s).
template <typename S, int N>
struct JointLimits {
  Vector<S, N> q_min = Vector<S, N>::Constant(-math::pi<S>());
  Vector<S, N> q_max = Vector<S, N>::Constant(math::pi<S>());
  Vector<S, N> qdot_max = Vector<S, N>::Ones();  ///< every one > 0
};

template <typename S, int N>
struct SerialChain {
  static_assert(N >= 1 && N <= kMaxJoints, "a chain has 1 to kMaxJoints joints");
  static constexpr int kJoints = N;
  static constexpr int kTaskDim = 3;
  static constexpr int kOrigins = N + 2;  ///< base, the N frame origins, the tool
  using Scalar = S;

  DhJoint<S> joints[N] = {};
  JointLimits<S, N> limits;
  /// Frame 0 → world.
  Matrix<S, 3> base_rotation = Matrix<S, 3>::Identity();
  Vector<S, 3> base_position = Vector<S, 3>::Zero();
  /// The tool point in frame N.
  Vector<S, 3> tool = Vector<S, 3>::Zero();
  /// Radius of link k (origin k → origin k+1), m; link N is frame N's origin → the tool.
  S link_radius[N + 1] = {};
};

template <typename S, int N>
struct PlanarChain {
  static_assert(N >= 1 && N <= kMaxJoints, "a chain has 1 to kMaxJoints joints");
  static constexpr int kJoints = N;
  static constexpr int kTaskDim = 2;
  static constexpr int kOrigins = N + 1;  ///< base, the end of every link (the last: the tool)
  using Scalar = S;

  Vector<S, N> lengths = Vector<S, N>::Ones();  ///< m
  JointLimits<S, N> limits;
  Vector<S, 2> base_position = Vector<S, 2>::Zero();
  S base_angle = S(0);  ///< rad, of the first link at q = 0
  /// Radius of link k (origin k → origin k+1), m.
  S link_radius[N] = {};
};

namespace detail {

// Frame k from frame k−1 (standard DH): rotation Rz(θ)Rx(α), translation (a cos θ, a sin θ, d).
template <typename S>
inline void dh_step(const DhJoint<S>& j, S q, Matrix<S, 3>* rotation, Vector<S, 3>* position) {
  const S theta = j.type == JointType::revolute ? j.theta + q : j.theta;
  const S d = j.type == JointType::prismatic ? j.d + q : j.d;
  const math::SinCos<S> t = math::sin_cos(theta), al = math::sin_cos(j.alpha);
  const S ct = t.cos, st = t.sin, ca = al.cos, sa = al.sin;
  Matrix<S, 3> a;
  a << ct, -st * ca, st * sa,
       st, ct * ca, -ct * sa,
       S(0), sa, ca;
  const Vector<S, 3> p(j.a * ct, j.a * st, d);
  *position += *rotation * p;
  *rotation = *rotation * a;
}

// The world frames of every joint axis: z_{k−1} and origin k−1 for joint k (k = 1..N), and
// the tool point. Writes origins[0..N+1].
template <typename S, int N>
inline void serial_frames(const SerialChain<S, N>& c, const VectorArg<S, N>& q, Vector<S, 3>* axes,
                          Vector<S, 3>* origins) {
  Matrix<S, 3> r = c.base_rotation;
  Vector<S, 3> p = c.base_position;
  origins[0] = p;
  for (int k = 0; k < N; ++k) {
    if (axes != nullptr) axes[k] = r.col(2);
    dh_step(c.joints[k], q[k], &r, &p);
    origins[k + 1] = p;
  }
  origins[N + 1] = p + r * c.tool;
}

}  // namespace detail

/// Tool point in the world frame.
template <typename S, int N>
inline Vector<S, 3> tool_position(const SerialChain<S, N>& c, const VectorArg<S, N>& q) {
  Vector<S, 3> origins[N + 2];
  detail::serial_frames(c, q, static_cast<Vector<S, 3>*>(nullptr), origins);
  return origins[N + 1];
}

/// Base, frame origins 1..N, tool: kOrigins points into `origins`; returns kOrigins.
template <typename S, int N>
inline int joint_origins(const SerialChain<S, N>& c, const VectorArg<S, N>& q, Vector<S, 3>* origins) {
  detail::serial_frames(c, q, static_cast<Vector<S, 3>*>(nullptr), origins);
  return SerialChain<S, N>::kOrigins;
}

/// Tool point (end of the last link).
template <typename S, int N>
inline Vector<S, 2> tool_position(const PlanarChain<S, N>& c, const VectorArg<S, N>& q) {
  Vector<S, 2> p = c.base_position;
  S phi = c.base_angle;
  for (int k = 0; k < N; ++k) {
    phi += q[k];
    const math::SinCos<S> t = math::sin_cos(phi);
    p += c.lengths[k] * Vector<S, 2>(t.cos, t.sin);
  }
  return p;
}

/// Base and the end of every link: kOrigins points; returns kOrigins.
template <typename S, int N>
inline int joint_origins(const PlanarChain<S, N>& c, const VectorArg<S, N>& q, Vector<S, 2>* origins) {
  origins[0] = c.base_position;
  S phi = c.base_angle;
  for (int k = 0; k < N; ++k) {
    phi += q[k];
    const math::SinCos<S> t = math::sin_cos(phi);
    origins[k + 1] = origins[k] + c.lengths[k] * Vector<S, 2>(t.cos, t.sin);
  }
  return PlanarChain<S, N>::kOrigins;
}

/// The frames of a chain at q: what the tool point, the position Jacobian and the link check
/// all start from. arm_step needs the three at the same q and computes the frames once
/// (forward kinematics is a sine and a cosine per joint: on a Cortex-M0 in Q16.16, 3,300
/// instructions each time).
template <typename Chain>
struct ChainFrames;
template <typename S, int N>
struct ChainFrames<PlanarChain<S, N>> {
  Vector<S, 2> origins[N + 1];  ///< joint_origins
};
template <typename S, int N>
struct ChainFrames<SerialChain<S, N>> {
  Vector<S, 3> axes[N];         ///< z_{k−1}, joint k's axis
  Vector<S, 3> origins[N + 2];  ///< joint_origins
};

// Out of line (both): arm_step calls it twice (now and ahead), and the q-overloads of the
// Jacobian, the link check and the joint velocities each once.
template <typename S, int N>
ROAM_DETAIL_OUT_OF_LINE ChainFrames<PlanarChain<S, N>> chain_frames(const PlanarChain<S, N>& c, const VectorArg<S, N>& q) {
  ChainFrames<PlanarChain<S, N>> f;
  joint_origins(c, q, f.origins);
  return f;
}
template <typename S, int N>
ROAM_DETAIL_OUT_OF_LINE ChainFrames<SerialChain<S, N>> chain_frames(const SerialChain<S, N>& c, const VectorArg<S, N>& q) {
  ChainFrames<SerialChain<S, N>> f;
  detail::serial_frames(c, q, f.axes, f.origins);
  return f;
}

/// The tool point of frames (the last origin): the same value as tool_position(c, q).
template <typename Chain>
inline Vector<typename Chain::Scalar, Chain::kTaskDim> tool_position(const ChainFrames<Chain>& f) {
  return f.origins[Chain::kOrigins - 1];
}

/// ∂(tool position)/∂q from the frames at q: column k is z_{k−1} × (tool − o_{k−1}) for a
/// revolute joint, z_{k−1} for a prismatic one.
template <typename S, int N>
inline Eigen::Matrix<S, 3, N> position_jacobian(const SerialChain<S, N>& c, const ChainFrames<SerialChain<S, N>>& f) {
  Eigen::Matrix<S, 3, N> jac;
  for (int k = 0; k < N; ++k) {
    jac.col(k) = c.joints[k].type == JointType::revolute ? Vector<S, 3>(f.axes[k].cross(f.origins[N + 1] - f.origins[k]))
                                                         : f.axes[k];
  }
  return jac;
}
/// Planar: column k is e_z × (tool − o_k) = (−(y_tool − y_k), x_tool − x_k).
template <typename S, int N>
inline Eigen::Matrix<S, 2, N> position_jacobian(const PlanarChain<S, N>&, const ChainFrames<PlanarChain<S, N>>& f) {
  Eigen::Matrix<S, 2, N> jac;
  for (int k = 0; k < N; ++k) {
    const Vector<S, 2> r = f.origins[N] - f.origins[k];
    jac(0, k) = -r[1];
    jac(1, k) = r[0];
  }
  return jac;
}

/// ∂(tool position)/∂q at q (either chain).
template <typename S, int N>
inline Eigen::Matrix<S, 3, N> position_jacobian(const SerialChain<S, N>& c, const VectorArg<S, N>& q) {
  return position_jacobian(c, chain_frames(c, q));
}
template <typename S, int N>
inline Eigen::Matrix<S, 2, N> position_jacobian(const PlanarChain<S, N>& c, const VectorArg<S, N>& q) {
  return position_jacobian(c, chain_frames(c, q));
}

/// Radius of link k of either chain (origin k → origin k+1).
template <typename S, int N>
inline S link_radius(const SerialChain<S, N>& c, int k) {
  return c.link_radius[k];
}
template <typename S, int N>
inline S link_radius(const PlanarChain<S, N>& c, int k) {
  return c.link_radius[k];
}

}  // namespace roam

#endif  // ROAM_KINEMATIC_CHAIN_HPP_INCLUDED
