// Kinematics (roam/kinematic_chain.hpp, roam/joint_velocity_solver.hpp): forward kinematics
// against poses computed by hand, the Jacobian against central finite differences, damped least
// squares away from, near and at singularities, joint position and velocity limits, inverse
// kinematics, link clearance, and float / Q16.16 against double.
#include <doctest/doctest.h>

#include <roam/fixed_point.hpp>
#include <roam/roam.hpp>

#include <cmath>
#include <cstdint>
#include <random>

namespace {

constexpr double kPi = 3.14159265358979323846;

using V2 = roam::Vector<double, 2>;
using V3 = roam::Vector<double, 3>;

template <typename S>
roam::PlanarChain<S, 3> planar3() {
  roam::PlanarChain<S, 3> c;
  c.lengths << S(0.4), S(0.3), S(0.2);
  c.limits.q_min = roam::Vector<S, 3>::Constant(S(-2.6));
  c.limits.q_max = roam::Vector<S, 3>::Constant(S(2.6));
  c.limits.qdot_max = roam::Vector<S, 3>::Constant(S(2.0));
  return c;
}

// Universal Robots UR5, standard DH as Universal Robots publishes it.
template <typename S>
roam::SerialChain<S, 6> ur5() {
  roam::SerialChain<S, 6> c;
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  for (int k = 0; k < 6; ++k) {
    c.joints[k].a = S(a[k]);
    c.joints[k].d = S(d[k]);
    c.joints[k].alpha = S(alpha[k]);
  }
  c.limits.q_min = roam::Vector<S, 6>::Constant(S(-2 * kPi));
  c.limits.q_max = roam::Vector<S, 6>::Constant(S(2 * kPi));
  c.limits.qdot_max = roam::Vector<S, 6>::Constant(S(3.14));
  return c;
}

// Revolute, prismatic (vertical slide), revolute: a SCARA-like chain with a prismatic joint.
roam::SerialChain<double, 3> rpr() {
  roam::SerialChain<double, 3> c;
  c.joints[0].a = 0.35;
  c.joints[1].type = roam::JointType::prismatic;
  c.joints[1].d = 0.1;
  c.joints[2].a = 0.25;
  c.limits.q_min << -2.5, -0.2, -2.5;
  c.limits.q_max << 2.5, 0.2, 2.5;
  c.limits.qdot_max << 2.0, 0.5, 2.0;
  return c;
}

template <typename Chain>
Eigen::Matrix<double, Chain::kTaskDim, Chain::kJoints> numeric_jacobian(const Chain& c,
                                                                        const roam::Vector<double, Chain::kJoints>& q) {
  Eigen::Matrix<double, Chain::kTaskDim, Chain::kJoints> j;
  const double h = 1e-6;
  for (int k = 0; k < Chain::kJoints; ++k) {
    roam::Vector<double, Chain::kJoints> qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    j.col(k) = (roam::tool_position(c, qp) - roam::tool_position(c, qm)) / (2 * h);
  }
  return j;
}

template <int N>
roam::Vector<double, N> random_q(std::mt19937& rng, double span) {
  std::uniform_real_distribution<double> u(-span, span);
  roam::Vector<double, N> q;
  for (int k = 0; k < N; ++k) q[k] = u(rng);
  return q;
}

template <int D>
roam::Vector<roam::q16_16, D> to_q(const roam::Vector<double, D>& v) {
  roam::Vector<roam::q16_16, D> r;
  for (int k = 0; k < D; ++k) r[k] = roam::q16_16(v[k]);
  return r;
}

}  // namespace

TEST_CASE("kinematics: planar forward kinematics and origins match hand-computed poses") {
  const auto c = planar3<double>();
  // q = (π/2, −π/2, 0): up 0.4, then right 0.3 + 0.2.
  const roam::Vector<double, 3> q(kPi / 2, -kPi / 2, 0.0);
  const V2 x = roam::tool_position(c, q);
  CHECK(x[0] == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(x[1] == doctest::Approx(0.4).epsilon(1e-12));
  V2 o[4];
  REQUIRE(roam::joint_origins(c, q, o) == 4);
  CHECK(o[0].norm() == 0.0);
  CHECK((o[1] - V2(0.0, 0.4)).norm() < 1e-12);
  CHECK((o[2] - V2(0.3, 0.4)).norm() < 1e-12);
  CHECK((o[3] - x).norm() == 0.0);
  // Base pose: moved and turned by π/2, the stretched arm points along +y.
  auto moved = c;
  moved.base_position = V2(1.0, -1.0);
  moved.base_angle = kPi / 2;
  const V2 y = roam::tool_position(moved, roam::Vector<double, 3>::Zero());
  CHECK((y - V2(1.0, -0.1)).norm() < 1e-12);
}

TEST_CASE("kinematics: UR5 (standard DH) at q = 0 and a quarter turn of the base") {
  const auto c = ur5<double>();
  // Worked by hand through the DH product: x = a2 + a3, y = −(d4 + d6), z = d1 − d5.
  const V3 x = roam::tool_position(c, roam::Vector<double, 6>::Zero());
  CHECK(x[0] == doctest::Approx(-0.81725).epsilon(1e-12));
  CHECK(x[1] == doctest::Approx(-0.19145).epsilon(1e-12));
  CHECK(x[2] == doctest::Approx(0.089159 - 0.09465).epsilon(1e-12));
  // q1 = π/2 turns the whole arm about the base z axis: (x, y) → (−y, x).
  roam::Vector<double, 6> q = roam::Vector<double, 6>::Zero();
  q[0] = kPi / 2;
  const V3 r = roam::tool_position(c, q);
  CHECK((r - V3(0.19145, -0.81725, x[2])).norm() < 1e-12);
  V3 o[8];
  REQUIRE(roam::joint_origins(c, q, o) == 8);
  CHECK((o[7] - r).norm() == 0.0);
  CHECK((o[1] - V3(0, 0, 0.089159)).norm() < 1e-12);  // shoulder: d1 above the base
  // The base pose moves everything rigidly.
  auto moved = c;
  moved.base_position = V3(0.1, 0.2, 0.3);
  moved.base_rotation = Eigen::AngleAxisd(kPi / 2, V3::UnitZ()).toRotationMatrix();
  const V3 m = roam::tool_position(moved, roam::Vector<double, 6>::Zero());
  CHECK((m - (V3(0.1, 0.2, 0.3) + moved.base_rotation * x)).norm() < 1e-12);
}

TEST_CASE("kinematics: a prismatic joint slides its d, the tool offset sits in the last frame") {
  auto c = rpr();
  roam::Vector<double, 3> q(0.0, 0.15, 0.0);
  V3 x = roam::tool_position(c, q);
  CHECK((x - V3(0.6, 0.0, 0.25)).norm() < 1e-12);
  c.tool = V3(0.0, 0.0, -0.05);  // a tool pointing down the last z axis
  x = roam::tool_position(c, q);
  CHECK((x - V3(0.6, 0.0, 0.2)).norm() < 1e-12);
  q[0] = kPi / 2;
  x = roam::tool_position(c, q);
  CHECK((x - V3(0.0, 0.6, 0.2)).norm() < 1e-12);
}

TEST_CASE("kinematics: the planar shortcut equals the equivalent DH chain") {
  const auto p = planar3<double>();
  roam::SerialChain<double, 3> s;
  for (int k = 0; k < 3; ++k) s.joints[k].a = p.lengths[k];
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const roam::Vector<double, 3> q = random_q<3>(rng, kPi);
    const V2 a = roam::tool_position(p, q);
    const V3 b = roam::tool_position(s, q);
    CHECK((a - b.head<2>()).norm() < 1e-12);
    CHECK(std::fabs(b[2]) < 1e-15);
    const Eigen::Matrix<double, 3, 3> jb = roam::position_jacobian(s, q);
    CHECK((roam::position_jacobian(p, q) - jb.topRows<2>()).norm() < 1e-12);
  }
}

TEST_CASE("kinematics: Jacobians agree with central finite differences") {
  std::mt19937 rng(11);
  const auto p = planar3<double>();
  const auto u = ur5<double>();
  const auto r = rpr();
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    const auto qp = random_q<3>(rng, kPi);
    worst = std::fmax(worst, (roam::position_jacobian(p, qp) - numeric_jacobian(p, qp)).cwiseAbs().maxCoeff());
    const auto qu = random_q<6>(rng, 2 * kPi);
    worst = std::fmax(worst, (roam::position_jacobian(u, qu) - numeric_jacobian(u, qu)).cwiseAbs().maxCoeff());
    auto qr = random_q<3>(rng, 2.0);
    qr[1] *= 0.1;
    worst = std::fmax(worst, (roam::position_jacobian(r, qr) - numeric_jacobian(r, qr)).cwiseAbs().maxCoeff());
  }
  MESSAGE("largest |J − J_fd| over 600 poses: " << worst);
  CHECK(worst < 1e-8);
}

// arm_step computes the frames once and hands them to the tool point, the link check and the
// joint velocities; each must give what its q-overload gives, to the bit, in every scalar.
template <typename S, typename Chain>
void check_frames_equal_q_overloads(const Chain& c, int seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  roam::ObstacleSet<S, Chain::kTaskDim, 1> obstacles;
  roam::Obstacle<S, Chain::kTaskDim> o;
  o.center = roam::Vector<S, Chain::kTaskDim>::Constant(S(0.3));
  o.semi_axes = roam::Vector<S, Chain::kTaskDim>::Constant(S(0.1));
  obstacles.push_back(o);
  roam::DlsConfig<S> cfg;
  for (int i = 0; i < 200; ++i) {
    roam::Vector<S, Chain::kJoints> q;
    for (int k = 0; k < Chain::kJoints; ++k) q[k] = S(u(rng));
    const auto frames = roam::chain_frames(c, q);
    CHECK((roam::tool_position(frames) == roam::tool_position(c, q)));
    CHECK((roam::link_clearance(c, frames, obstacles.view()) == roam::link_clearance(c, q, obstacles.view())));
    const roam::Vector<S, Chain::kTaskDim> v = roam::Vector<S, Chain::kTaskDim>::Constant(S(0.1));
    roam::Vector<S, Chain::kJoints> a, b;
    const auto da = roam::joint_velocities(c, q, frames, v, cfg, &a);
    const auto db = roam::joint_velocities(c, q, v, cfg, &b);
    CHECK((a == b));
    CHECK(da.status == db.status);
  }
}

TEST_CASE("kinematics: the shared frames give what the q-overloads give, to the bit") {
  check_frames_equal_q_overloads<double>(planar3<double>(), 1);
  check_frames_equal_q_overloads<float>(planar3<float>(), 2);
  check_frames_equal_q_overloads<roam::q16_16>(planar3<roam::q16_16>(), 3);
  check_frames_equal_q_overloads<double>(ur5<double>(), 4);
  check_frames_equal_q_overloads<float>(ur5<float>(), 5);
}

TEST_CASE("dls: away from singularities the solution is exact and undamped") {
  std::mt19937 rng(3);
  const auto u = ur5<double>();
  roam::DlsConfig<double> cfg;
  cfg.manipulability_threshold = 1e-3;
  int checked = 0;
  for (int i = 0; i < 300; ++i) {
    const auto q = random_q<6>(rng, kPi);
    const V3 v = 0.05 * random_q<3>(rng, 1.0);
    roam::Vector<double, 6> qd;
    const auto info = roam::joint_velocities(u, q, v, cfg, &qd);
    REQUIRE(info.ok());
    if (info.manipulability < cfg.manipulability_threshold || info.scale < 1.0) continue;
    ++checked;
    CHECK(info.damping == 0.0);
    CHECK((roam::position_jacobian(u, q) * qd - v).norm() < 1e-12);
  }
  CHECK(checked > 200);
}

TEST_CASE("dls: at and near a singularity the joint speeds stay bounded and continuous") {
  // Planar 2-link, stretched (q2 = 0): no velocity along the arm is possible.
  roam::PlanarChain<double, 2> c;
  c.lengths << 0.5, 0.4;
  c.limits.q_min = roam::Vector<double, 2>::Constant(-3.0);
  c.limits.q_max = roam::Vector<double, 2>::Constant(3.0);
  c.limits.qdot_max = roam::Vector<double, 2>::Constant(1e3);  // no velocity limit: see the raw solution
  roam::DlsConfig<double> cfg;
  cfg.damping_max = 0.05;
  cfg.manipulability_threshold = 0.02;
  const V2 v(0.1, 0.05);  // mostly along the stretched arm
  // The largest change of |qdot| between neighbouring samples q2 = k·step across q2 = 0.
  auto largest_jump = [&](double step) {
    double prev_norm = -1, jump = 0;
    const int n = int(std::lround(0.2 / step));  // q2 over [−0.2, 0.2] rad
    for (int i = -n; i <= n; ++i) {
      const roam::Vector<double, 2> q(0.0, step * i);
      roam::Vector<double, 2> qd;
      const auto info = roam::joint_velocities(c, q, v, cfg, &qd);
      REQUIRE(info.ok());
      REQUIRE(std::isfinite(qd.norm()));
      if (info.damping > 0) CHECK(qd.norm() <= v.norm() / (2 * info.damping) * (1 + 1e-9));
      if (i == 0) {
        CHECK(info.manipulability == 0.0);
        CHECK(info.damping == doctest::Approx(cfg.damping_max));
      }
      if (prev_norm >= 0) jump = std::fmax(jump, std::fabs(qd.norm() - prev_norm));
      prev_norm = qd.norm();
    }
    return jump;
  };
  // Continuous (no step at the singularity or where the damping sets in): ten times finer
  // sampling, about ten times smaller changes.
  const double coarse = largest_jump(1e-4);
  const double fine = largest_jump(1e-5);
  MESSAGE("largest change of |qdot| between samples 0.1 mrad apart: " << coarse << ", 0.01 mrad apart: " << fine);
  CHECK(fine < coarse / 5);
  CHECK(coarse < 0.1);
  // The undamped pseudo-inverse there would be unbounded; the damped one is at most ‖v‖/(2λ).
  roam::Vector<double, 2> qd;
  CHECK(roam::joint_velocities(c, roam::Vector<double, 2>(0.0, 0.0), v, cfg, &qd).ok());
  CHECK(qd.norm() <= v.norm() / (2 * cfg.damping_max));
}

TEST_CASE("dls: velocity limits scale every joint alike, keeping the task direction") {
  auto c = planar3<double>();
  c.limits.qdot_max << 0.2, 0.5, 0.5;
  roam::DlsConfig<double> cfg;
  const roam::Vector<double, 3> q(0.3, 0.8, -0.6);
  const V2 v(0.5, 0.4);  // fast: beyond what the limits allow
  roam::Vector<double, 3> qd;
  const auto info = roam::joint_velocities(c, q, v, cfg, &qd);
  REQUIRE(info.ok());
  CHECK(info.scale < 1.0);
  double ratio = 0;
  for (int k = 0; k < 3; ++k) {
    CHECK(std::fabs(qd[k]) <= c.limits.qdot_max[k] * (1 + 1e-12));
    ratio = std::fmax(ratio, std::fabs(qd[k]) / c.limits.qdot_max[k]);
  }
  CHECK(ratio == doctest::Approx(1.0));  // one joint exactly at its limit
  const V2 achieved = roam::position_jacobian(c, q) * qd;
  CHECK(std::fabs(achieved[0] * v[1] - achieved[1] * v[0]) < 1e-12);  // parallel to v
  CHECK(achieved.dot(v) > 0);
  CHECK((achieved - info.scale * v).norm() < 1e-9);
}

TEST_CASE("dls: a joint at a position limit is held, the others take over") {
  auto c = planar3<double>();
  roam::DlsConfig<double> cfg;
  cfg.limit_margin = 1e-3;
  roam::Vector<double, 3> q(0.3, 0.8, -0.6);
  const V2 v(0.02, 0.03);
  roam::Vector<double, 3> free_qd;
  REQUIRE(roam::joint_velocities(c, q, v, cfg, &free_qd).ok());
  // Put the joint that moves most at the limit it moves toward.
  int k = 0;
  for (int i = 1; i < 3; ++i) {
    if (std::fabs(free_qd[i]) > std::fabs(free_qd[k])) k = i;
  }
  c.limits.q_max[k] = free_qd[k] > 0 ? q[k] : 3.0;
  c.limits.q_min[k] = free_qd[k] < 0 ? q[k] : -3.0;
  roam::Vector<double, 3> qd;
  const auto info = roam::joint_velocities(c, q, v, cfg, &qd);
  REQUIRE(info.ok());
  CHECK(info.frozen == (1u << k));
  CHECK(qd[k] == 0.0);
  // Two joints left for a 2D task: the task velocity is still met exactly.
  CHECK((roam::position_jacobian(c, q) * qd - v).norm() < 1e-9);
  // Moving back out of the limit is allowed.
  roam::Vector<double, 3> back;
  const auto binfo = roam::joint_velocities(c, q, V2(-v), cfg, &back);
  CHECK(binfo.frozen == 0u);
  CHECK(back[k] * free_qd[k] < 0);
  // Beyond the limit: still only back.
  q[k] += free_qd[k] > 0 ? 0.1 : -0.1;
  REQUIRE(roam::joint_velocities(c, q, v, cfg, &qd).ok());
  CHECK(qd[k] * free_qd[k] <= 0);
}

TEST_CASE("dls: with a horizon no joint crosses a limit within it") {
  auto c = planar3<double>();
  roam::DlsConfig<double> cfg;
  cfg.horizon_s = 0.1;
  std::mt19937 rng(5);
  for (int i = 0; i < 500; ++i) {
    const auto q = random_q<3>(rng, 2.5);
    const V2 v = random_q<2>(rng, 0.5);
    roam::Vector<double, 3> qd;
    REQUIRE(roam::joint_velocities(c, q, v, cfg, &qd).ok());
    for (int k = 0; k < 3; ++k) {
      const double next = q[k] + qd[k] * cfg.horizon_s;
      CHECK(next <= c.limits.q_max[k] + 1e-12);
      CHECK(next >= c.limits.q_min[k] - 1e-12);
    }
  }
}

TEST_CASE("dls: non-finite inputs and invalid configurations give zeros and a fault") {
  const auto c = planar3<double>();
  roam::DlsConfig<double> cfg;
  roam::Vector<double, 3> qd = roam::Vector<double, 3>::Ones();
  const double nan = std::nan("");
  auto info = roam::joint_velocities(c, roam::Vector<double, 3>(0.1, nan, 0.0), V2(0.1, 0.0), cfg, &qd);
  CHECK(info.status == roam::kFaultNonFiniteInput);
  CHECK(qd.isZero(0));
  qd.setOnes();
  info = roam::joint_velocities(c, roam::Vector<double, 3>(0.1, 0.2, 0.0), V2(INFINITY, 0.0), cfg, &qd);
  CHECK(info.status == roam::kFaultNonFiniteInput);
  CHECK(qd.isZero(0));
  cfg.damping_max = 0;  // undamped: unbounded at singularities, refused
  CHECK_FALSE(roam::joint_velocities(c, roam::Vector<double, 3>(0.1, 0.2, 0.0), V2(0.1, 0.0), cfg, &qd).ok());
  cfg = roam::DlsConfig<double>();
  auto empty = c;
  empty.limits.q_min[1] = empty.limits.q_max[1];
  CHECK_FALSE(roam::joint_velocities(empty, roam::Vector<double, 3>(0.1, 0.2, 0.0), V2(0.1, 0.0), cfg, &qd).ok());
  // Huge but finite task velocities: finite, within the limits.
  info = roam::joint_velocities(c, roam::Vector<double, 3>(0.1, 0.2, 0.0), V2(1e300, -1e300), cfg, &qd);
  if (info.ok()) {
    for (int k = 0; k < 3; ++k) CHECK(std::fabs(qd[k]) <= c.limits.qdot_max[k]);
  } else {
    CHECK(qd.isZero(0));
  }
}

TEST_CASE("ik: reaches reachable targets, stays within the limits") {
  const auto u = ur5<double>();
  roam::DlsConfig<double> cfg;
  cfg.damping_max = 0.01;
  std::mt19937 rng(9);
  for (int i = 0; i < 50; ++i) {
    const auto q_true = random_q<6>(rng, 1.5);
    const V3 target = roam::tool_position(u, q_true);
    roam::Vector<double, 6> q0 = q_true + 0.2 * random_q<6>(rng, 1.0);
    roam::Vector<double, 6> q;
    const double err = roam::inverse_kinematics(u, target, q0, cfg, 200, &q);
    CHECK(err < 1e-6);
    CHECK((roam::tool_position(u, q) - target).norm() == doctest::Approx(err));
  }
  auto p = planar3<double>();
  p.limits.q_max[0] = 0.2;
  roam::Vector<double, 3> q;
  roam::inverse_kinematics(p, V2(0.0, 0.8), roam::Vector<double, 3>::Zero(), cfg, 200, &q);
  CHECK(q[0] <= 0.2);
}

TEST_CASE("link clearance: distances of the links from obstacles") {
  roam::PlanarChain<double, 1> c;
  c.lengths << 1.0;
  c.link_radius[0] = 0.05;
  roam::ObstacleSet<double, 2, 4> obs;
  roam::Obstacle<double, 2> circle;
  circle.center = V2(0.5, 0.3);
  circle.semi_axes = V2(0.1, 0.1);
  obs.push_back(circle);
  const roam::Vector<double, 1> q(0.0);
  // Nearest sample (0.5, 0) is 0.2 from the circle; minus the radius and half the spacing (1/8).
  CHECK(roam::link_clearance(c, q, obs.view()) == doctest::Approx(0.2 - 0.05 - 0.0625));
  // Turned into the circle: negative.
  CHECK(roam::link_clearance(c, roam::Vector<double, 1>(std::atan2(0.3, 0.5)), obs.view()) < 0);
  // A hull around the arm does not count (the tool's avoidance keeps it inside).
  roam::ObstacleSet<double, 2, 4> hull;
  roam::Obstacle<double, 2> b;
  b.semi_axes = V2(3, 3);
  b.boundary = true;
  hull.push_back(b);
  CHECK(roam::link_clearance(c, q, hull.view()) == std::numeric_limits<double>::max());
  CHECK_FALSE(std::isfinite(roam::link_clearance(c, roam::Vector<double, 1>(std::nan("")), obs.view())));
  CHECK_FALSE(std::isfinite(roam::link_clearance_or_bound(c, roam::chain_frames(c, roam::Vector<double, 1>(std::nan(""))), obs.view())));
  // The look-ahead form: the same value where a link touches, a bound ≥ 0 (here no Γ at all:
  // the circle lies beyond its bounding distance from the link) where none does.
  const roam::Vector<double, 1> into(std::atan2(0.3, 0.5));
  CHECK(roam::link_clearance_or_bound(c, roam::chain_frames(c, into), obs.view()) == roam::link_clearance(c, into, obs.view()));
  const double bound = roam::link_clearance_or_bound(c, roam::chain_frames(c, q), obs.view());
  CHECK(bound >= 0);
  CHECK(bound <= roam::link_clearance(c, q, obs.view()));
  // 3D: the UR5's links against a sphere on its forearm.
  const auto u = ur5<double>();
  roam::ObstacleSet<double, 3, 4> s;
  roam::Obstacle<double, 3> sphere;
  sphere.center = V3(-0.6, 0.0, 0.089159);
  sphere.semi_axes = V3::Constant(0.05);
  s.push_back(sphere);
  CHECK(roam::link_clearance(u, roam::Vector<double, 6>::Zero(), s.view()) < 0);
  sphere.center[2] += 0.5;
  roam::ObstacleSet<double, 3, 4> far;
  far.push_back(sphere);
  CHECK(roam::link_clearance(u, roam::Vector<double, 6>::Zero(), far.view()) > 0.3);
}

namespace {

// link_clearance as it was first written: every sample of every link against every obstacle.
template <typename Chain>
typename Chain::Scalar every_sample_clearance(const Chain& chain, const roam::Vector<typename Chain::Scalar, Chain::kJoints>& q,
                                              roam::ObstacleView<typename Chain::Scalar, Chain::kTaskDim> obstacles) {
  using S = typename Chain::Scalar;
  constexpr int D = Chain::kTaskDim;
  roam::Vector<S, D> origins[Chain::kOrigins];
  const int n = roam::joint_origins(chain, q, origins);
  S least = std::numeric_limits<S>::max();
  for (int k = 0; k + 1 < n; ++k) {
    const roam::Vector<S, D> a = origins[k];
    const roam::Vector<S, D> step = (origins[k + 1] - a) / S(roam::kLinkSamples - 1);
    const S half_spacing = roam::math::norm(step) / S(2);
    for (int s = 0; s < roam::kLinkSamples; ++s) {
      const roam::Vector<S, D> p = a + S(s) * step;
      for (int i = 0; i < obstacles.size(); ++i) {
        if (obstacles[i].boundary) continue;
        least = roam::math::min(least, roam::gamma_at(obstacles[i], p) - S(1) - roam::link_radius(chain, k) - half_spacing);
      }
    }
  }
  return least;
}

// Random obstacles around a chain's reach, random poses: the bounded link check must give the
// every-sample value to the bit. Returns the mismatches; *near counts poses within 5 cm of
// touching (where skipping a pair wrongly would show).
template <typename Chain>
int clearance_mismatches(Chain chain, double reach, unsigned seed, int* near) {
  using S = typename Chain::Scalar;
  constexpr int D = Chain::kTaskDim;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), size(0.02, 0.25);
  for (int k = 0; k < Chain::kOrigins - 1; ++k) chain.link_radius[k] = S(0.01 + 0.03 * (u(rng) + 1) / 2);
  int mismatches = 0;
  for (int n = 0; n < 400; ++n) {
    roam::ObstacleSet<S, D, 4> obs;
    const int count = 1 + n % 4;
    for (int i = 0; i < count; ++i) {
      roam::Obstacle<S, D> o;
      o.shape = (n + i) % 2 ? roam::Shape::box : roam::Shape::ellipse;
      o.boundary = (n + i) % 7 == 6;
      for (int j = 0; j < D; ++j) {
        o.center[j] = S(reach * u(rng));
        o.semi_axes[j] = S(o.boundary ? 3 * reach : size(rng));
      }
      o.margin = S(0.02 * (u(rng) + 1));
      if constexpr (D == 2) o.rotation = roam::rotation_2d(S(3 * u(rng)));
      obs.push_back(o);
    }
    roam::Vector<S, Chain::kJoints> q;
    for (int k = 0; k < Chain::kJoints; ++k) q[k] = S(2.5 * u(rng));
    const S fast = roam::link_clearance(chain, q, obs.view());
    const S every = every_sample_clearance(chain, q, obs.view());
    if (!(fast == every)) ++mismatches;
    // The look-ahead form: the clearance itself where negative, a lower bound ≥ 0 elsewhere.
    const S sign_only = roam::link_clearance_or_bound(chain, roam::chain_frames(chain, q), obs.view());
    if (every < S(0) ? !(sign_only == every) : !(sign_only >= S(0) && sign_only <= every)) ++mismatches;
    if (every > S(-0.05) && every < S(0.05)) ++*near;
  }
  return mismatches;
}

}  // namespace

TEST_CASE("link clearance: the bounded check gives every sample's least clearance, to the bit; the look-ahead form its sign") {
  int near = 0;
  CHECK(clearance_mismatches(planar3<double>(), 0.9, 1, &near) == 0);
  CHECK(clearance_mismatches(planar3<float>(), 0.9, 2, &near) == 0);
  CHECK(clearance_mismatches(planar3<roam::q16_16>(), 0.9, 3, &near) == 0);
  CHECK(clearance_mismatches(ur5<double>(), 0.9, 4, &near) == 0);
  CHECK(clearance_mismatches(ur5<float>(), 0.9, 5, &near) == 0);
  CHECK(clearance_mismatches(ur5<roam::q16_16>(), 0.9, 6, &near) == 0);
  CHECK(near > 100);  // the cases where a wrongly skipped pair would change the sign
}

TEST_CASE("kinematics: float and Q16.16 agree with double") {
  std::mt19937 rng(13);
  const auto pd = planar3<double>();
  const auto pf = planar3<float>();
  const auto pq = planar3<roam::q16_16>();
  const auto ud = ur5<double>();
  const auto uq = ur5<roam::q16_16>();
  roam::DlsConfig<double> cd;
  roam::DlsConfig<float> cf;
  roam::DlsConfig<roam::q16_16> cq;
  double fk_f = 0, fk_q = 0, dls_f = 0, dls_q = 0, fk_uq = 0, dls_uq = 0;
  for (int i = 0; i < 300; ++i) {
    const auto q = random_q<3>(rng, 2.5);
    const V2 v = random_q<2>(rng, 0.2);
    const roam::Vector<float, 3> qf = q.cast<float>();
    roam::Vector<roam::q16_16, 3> qq;
    for (int k = 0; k < 3; ++k) qq[k] = roam::q16_16(q[k]);
    fk_f = std::fmax(fk_f, (roam::tool_position(pf, qf).cast<double>() - roam::tool_position(pd, q)).norm());
    const auto xq = roam::tool_position(pq, qq);
    fk_q = std::fmax(fk_q, (V2(double(xq[0]), double(xq[1])) - roam::tool_position(pd, q)).norm());
    roam::Vector<double, 3> qdd;
    roam::Vector<float, 3> qdf = roam::Vector<float, 3>::Zero();  // GCC 12 -Wmaybe-uninitialized (false)
    roam::Vector<roam::q16_16, 3> qdq;
    const auto id = roam::joint_velocities(pd, q, v, cd, &qdd);
    REQUIRE(id.ok());
    REQUIRE(roam::joint_velocities(pf, qf, v.cast<float>(), cf, &qdf).ok());
    const roam::Vector<roam::q16_16, 2> vq = to_q(v);
    REQUIRE(roam::joint_velocities(pq, qq, vq, cq, &qdq).ok());
    if (id.manipulability > 2 * cd.manipulability_threshold) {  // well conditioned: compare
      dls_f = std::fmax(dls_f, (qdf.cast<double>() - qdd).norm());
      roam::Vector<double, 3> back;
      for (int k = 0; k < 3; ++k) back[k] = double(qdq[k]);
      dls_q = std::fmax(dls_q, (back - qdd).norm() / std::fmax(qdd.norm(), 1e-3));
    }
    const auto q6 = random_q<6>(rng, kPi);
    roam::Vector<roam::q16_16, 6> q6q;
    for (int k = 0; k < 6; ++k) q6q[k] = roam::q16_16(q6[k]);
    const auto xu = roam::tool_position(uq, q6q);
    fk_uq = std::fmax(fk_uq, (V3(double(xu[0]), double(xu[1]), double(xu[2])) - roam::tool_position(ud, q6)).norm());
    const V3 v3 = random_q<3>(rng, 0.1);
    roam::Vector<double, 6> q6d;
    const auto iu = roam::joint_velocities(ud, q6, v3, cd, &q6d);
    roam::Vector<roam::q16_16, 6> q6dq;
    const roam::Vector<roam::q16_16, 3> v3q = to_q(v3);
    REQUIRE(roam::joint_velocities(uq, q6q, v3q, cq, &q6dq).ok());
    if (iu.manipulability > 2 * cd.manipulability_threshold) {
      roam::Vector<double, 6> back;
      for (int k = 0; k < 6; ++k) back[k] = double(q6dq[k]);
      dls_uq = std::fmax(dls_uq, (back - q6d).norm() / std::fmax(q6d.norm(), 1e-3));
    }
  }
  MESSAGE("planar3 FK: float " << fk_f << " m, Q16.16 " << fk_q << " m; DLS: float " << dls_f << " rad/s, Q16.16 relative "
                                << dls_q << "; UR5 FK Q16.16 " << fk_uq << " m, DLS relative " << dls_uq);
  CHECK(fk_f < 1e-6);
  CHECK(fk_q < 1e-4);
  CHECK(dls_f < 1e-4);
  CHECK(dls_q < 2e-2);
  CHECK(fk_uq < 2e-4);
  CHECK(dls_uq < 2e-2);
}

namespace {

// A planar 3-link arm driven by a scene (linear DS + one circle) through arm_step, integrated
// with Euler steps of dt; returns the number of steps to the goal (−1: none), and the least Γ
// of the tool and the least link clearance seen.
struct ArmRun {
  int steps = -1;
  double least_tool_gamma = 1e9;
  double least_clearance = 1e9;
  std::uint32_t status = 0;
};

ArmRun run_arm(const roam::PlanarChain<double, 3>& arm, const roam::Scene<double, 2, 4>& scene,
               roam::Vector<double, 3> q, double dt, int max_steps) {
  roam::ArmConfig<double, 2> cfg;
  cfg.attractor = scene.dynamics.attractor;
  cfg.goal_tolerance = 0.005;
  cfg.dls.horizon_s = dt;
  auto field = [&](const V2& x) { return roam::evaluate(scene, x); };
  ArmRun r;
  for (int i = 0; i < max_steps; ++i) {
    const auto s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, q);
    r.status |= s.status;
    if (s.goal) {
      r.steps = i;
      return r;
    }
    if (!s.ok()) return r;
    for (const auto& o : scene.obstacles) r.least_tool_gamma = std::fmin(r.least_tool_gamma, roam::gamma_at(o, s.tool));
    r.least_clearance = std::fmin(r.least_clearance, s.clearance);
    for (int k = 0; k < 3; ++k) {
      CHECK(q[k] <= arm.limits.q_max[k] + 1e-12);
      CHECK(q[k] >= arm.limits.q_min[k] - 1e-12);
    }
    q += s.qdot * dt;
  }
  return r;
}

}  // namespace

TEST_CASE("arm_step: a planar arm reaches the attractor around an obstacle, links clear") {
  auto arm = planar3<double>();
  arm.limits.qdot_max = roam::Vector<double, 3>::Constant(1.5);
  for (double& r : arm.link_radius) r = 0.02;
  roam::Scene<double, 2, 4> scene;
  scene.dynamics.attractor = V2(-0.3, 0.5);
  scene.dynamics.max_speed = 0.3;
  roam::Obstacle<double, 2> circle;
  circle.center = V2(0.1, 0.56);
  circle.semi_axes = V2(0.06, 0.06);
  scene.obstacles.push_back(circle);
  const roam::Vector<double, 3> q0(0.2, 0.9, 0.6);  // tool at about (0.50, 0.55): right of the obstacle
 // The straight line from the tool's start to the attractor crosses the obstacle.
  const V2 x0 = roam::tool_position(arm, q0);
  double straight = 1e9;
  for (int i = 0; i <= 100; ++i) straight = std::fmin(straight, roam::gamma_at(circle, V2(x0 + 0.01 * i * (scene.dynamics.attractor - x0))));
  REQUIRE(straight < 1.0);
  const ArmRun r = run_arm(arm, scene, q0, 0.01, 3000);
  MESSAGE("steps " << r.steps << ", least tool Γ " << r.least_tool_gamma << ", least link clearance "
                   << r.least_clearance << " m, status " << r.status);
  CHECK(r.steps > 0);
  CHECK(r.least_tool_gamma > 1.0);
  CHECK(r.least_clearance >= 0.0);
  CHECK((r.status & roam::kFaultMask) == 0);
}

TEST_CASE("arm_step: the arm is stopped before a link enters an obstacle") {
  // The obstacle sits on the elbow's way, away from the tool's path: the tool's avoidance does
  // not see it, the link check must.
  auto arm = planar3<double>();
  for (double& r : arm.link_radius) r = 0.02;
  roam::Scene<double, 2, 4> scene;
  scene.dynamics.attractor = V2(-0.5, 0.3);
  roam::Obstacle<double, 2> post;
  post.center = V2(0.0, 0.42);
  post.semi_axes = V2(0.03, 0.03);
  scene.obstacles.push_back(post);
  const roam::Vector<double, 3> q0(0.3, 0.6, 0.4);
  const ArmRun r = run_arm(arm, scene, q0, 0.01, 3000);
  CHECK(r.steps < 0);
  CHECK((r.status & roam::kFaultLinkCollision) != 0);
  CHECK(r.least_clearance >= 0.0);  // stopped while every link was still clear
}

TEST_CASE("arm_step: faults and the goal") {
  auto arm = planar3<double>();
  roam::Scene<double, 2, 4> scene;
  scene.dynamics.attractor = roam::tool_position(arm, roam::Vector<double, 3>(0.1, 0.2, 0.3));
  roam::ArmConfig<double, 2> cfg;
  cfg.attractor = scene.dynamics.attractor;
  cfg.goal_tolerance = 0.01;
  auto field = [&](const V2& x) { return roam::evaluate(scene, x); };
  auto s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, roam::Vector<double, 3>(0.1, 0.2, 0.3));
  CHECK(s.goal);
  CHECK(s.qdot.isZero(0));
  s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, roam::Vector<double, 3>(0.1, std::nan(""), 0.3));
  CHECK(s.status == roam::kFaultNonFiniteInput);
  s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, roam::Vector<double, 3>(2.7, 0.2, 0.3));
  CHECK(s.status == roam::kFaultJointLimit);
  CHECK(s.qdot.isZero(0));
  // Within the tolerance beyond a limit: allowed, and only driven back.
  s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, roam::Vector<double, 3>(2.61, 0.2, 0.3));
  CHECK(s.ok());
  CHECK(s.qdot[0] <= 0.0);
  // A link already inside an obstacle.
  roam::Obstacle<double, 2> o;
  o.center = V2(0.2, 0.0);
  o.semi_axes = V2(0.05, 0.05);
  scene.obstacles.push_back(o);
  s = roam::arm_step(arm, cfg, scene.obstacles.view(), field, roam::Vector<double, 3>(0.0, 0.0, 0.0));
  CHECK(s.status == roam::kFaultLinkCollision);
}
