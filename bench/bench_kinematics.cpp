// ns per call of the arm kinematics (roam/kinematic_chain.hpp, roam/joint_velocity_solver.hpp,
// roam/arm_controller.hpp), cycling through 256 joint configurations drawn once with a fixed
// seed. One benchmark iteration = one call.
//   Planar3  the planar 3-link arm of examples/robots/planar_3link.json (0.4, 0.3, 0.2 m)
//   Arm6     the Universal Robots UR5, standard DH as Universal Robots publishes it
//   _FK      tool_position;  _DLS  joint_velocities (the Jacobian's FK included) for a task
//            velocity of 0.3 m/s in a random direction
//   BM_ArmStep_Planar3  one arm_step: FK, link check, the scene's field (linear dynamics, two
//            obstacles, ROAM) at the tool, DLS, link check ahead — at configurations whose
//            links clear both obstacles (a faulted cycle returns early and would flatter it)
#include <benchmark/benchmark.h>

#include <roam/roam.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kConfigurations = 256;

template <typename S>
roam::PlanarChain<S, 3> planar3() {
  roam::PlanarChain<S, 3> c;
  c.lengths << S(0.4), S(0.3), S(0.2);
  c.limits.q_min = roam::Vector<S, 3>::Constant(S(-150 * kPi / 180));
  c.limits.q_max = roam::Vector<S, 3>::Constant(S(150 * kPi / 180));
  c.limits.qdot_max << S(2), S(2), S(3);
  c.link_radius[0] = S(0.03);
  c.link_radius[1] = S(0.025);
  c.link_radius[2] = S(0.02);
  return c;
}

template <typename S>
roam::SerialChain<S, 6> arm6() {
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
  c.limits.qdot_max = roam::Vector<S, 6>::Constant(S(kPi));
  return c;
}

/// Joint configurations within ±`range` rad, and task velocities of 0.3 m/s, one per configuration.
template <typename Chain>
struct Inputs {
  using S = typename Chain::Scalar;
  std::vector<roam::Vector<S, Chain::kJoints>> q;
  std::vector<roam::Vector<S, Chain::kTaskDim>> v;
  explicit Inputs(double range) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> joint(-range, range);
    std::normal_distribution<double> dir(0, 1);
    for (int i = 0; i < kConfigurations; ++i) {
      roam::Vector<S, Chain::kJoints> qi;
      for (int k = 0; k < Chain::kJoints; ++k) qi[k] = S(joint(rng));
      roam::Vector<double, Chain::kTaskDim> vi;
      for (int k = 0; k < Chain::kTaskDim; ++k) vi[k] = dir(rng);
      q.push_back(qi);
      v.push_back((0.3 * vi.normalized()).template cast<S>());
    }
  }
};

template <typename Chain>
void fk(benchmark::State& state, const Chain& chain, const Inputs<Chain>& in) {
  std::size_t i = 0;
  for (auto _ : state) {
    auto x = roam::tool_position(chain, in.q[i]);
    benchmark::DoNotOptimize(x);
    if (++i == in.q.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename Chain>
void dls(benchmark::State& state, const Chain& chain, const Inputs<Chain>& in) {
  using S = typename Chain::Scalar;
  const roam::DlsConfig<S> cfg;
  std::size_t i = 0;
  for (auto _ : state) {
    roam::Vector<S, Chain::kJoints> qdot;
    auto info = roam::joint_velocities(chain, in.q[i], in.v[i], cfg, &qdot);
    benchmark::DoNotOptimize(info);
    benchmark::DoNotOptimize(qdot);
    if (++i == in.q.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
}

template <typename S>
void BM_Kinematics_Planar3_FK(benchmark::State& state) {
  static const Inputs<roam::PlanarChain<S, 3>> in(2.6);
  fk(state, planar3<S>(), in);
}
template <typename S>
void BM_Kinematics_Planar3_DLS(benchmark::State& state) {
  static const Inputs<roam::PlanarChain<S, 3>> in(2.6);
  dls(state, planar3<S>(), in);
}
template <typename S>
void BM_Kinematics_Arm6_FK(benchmark::State& state) {
  static const Inputs<roam::SerialChain<S, 6>> in(kPi);
  fk(state, arm6<S>(), in);
}
template <typename S>
void BM_Kinematics_Arm6_DLS(benchmark::State& state) {
  static const Inputs<roam::SerialChain<S, 6>> in(kPi);
  dls(state, arm6<S>(), in);
}

/// The planar arm in a scene of two obstacles; the attractor ahead of the arm.
template <typename S>
struct ArmScene {
  roam::PlanarChain<S, 3> arm = planar3<S>();
  roam::Scene<S, 2, 2> scene;
  roam::ArmConfig<S, 2> cfg;
  std::vector<roam::Vector<S, 3>> q;  ///< configurations whose cycle is not a fault nor the goal
  ArmScene() {
    scene.dynamics.attractor << S(0.55), S(-0.25);
    roam::Obstacle<S, 2> e;
    e.center << S(0.45), S(0.35);
    e.semi_axes << S(0.06), S(0.1);
    e.rotation = roam::rotation_2d(S(0.6));
    e.margin = S(0.01);
    scene.obstacles.push_back(e);
    roam::Obstacle<S, 2> b;
    b.shape = roam::Shape::box;
    b.center << S(0.6), S(0.05);
    b.semi_axes << S(0.04), S(0.03);
    b.rotation = roam::rotation_2d(S(0.3));
    scene.obstacles.push_back(b);
    cfg.attractor = scene.dynamics.attractor;
    cfg.goal_tolerance = S(0.005);
    cfg.lookahead_s = S(0.02);
    const Inputs<roam::PlanarChain<S, 3>> in(2.6);
    for (const auto& qi : in.q) {
      const auto s = step(qi);
      if (s.ok() && !s.goal) q.push_back(qi);
    }
  }
  roam::ArmStep<S, 2, 3> step(const roam::Vector<S, 3>& qi) const {
    return roam::arm_step(arm, cfg, scene.obstacles.view(),
                          [this](const roam::Vector<S, 2>& x) { return roam::evaluate(scene, x); }, qi);
  }
};

template <typename S>
void BM_ArmStep_Planar3(benchmark::State& state) {
  static const ArmScene<S> a;
  std::size_t i = 0;
  for (auto _ : state) {
    auto s = a.step(a.q[i]);
    benchmark::DoNotOptimize(s);
    if (++i == a.q.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["configurations"] = double(a.q.size());
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Kinematics_Planar3_FK, float);
BENCHMARK_TEMPLATE(BM_Kinematics_Planar3_FK, double);
BENCHMARK_TEMPLATE(BM_Kinematics_Planar3_DLS, float);
BENCHMARK_TEMPLATE(BM_Kinematics_Planar3_DLS, double);
BENCHMARK_TEMPLATE(BM_Kinematics_Arm6_FK, float);
BENCHMARK_TEMPLATE(BM_Kinematics_Arm6_FK, double);
BENCHMARK_TEMPLATE(BM_Kinematics_Arm6_DLS, float);
BENCHMARK_TEMPLATE(BM_Kinematics_Arm6_DLS, double);
BENCHMARK_TEMPLATE(BM_ArmStep_Planar3, float);
BENCHMARK_TEMPLATE(BM_ArmStep_Planar3, double);
