// LASA metrics (ds-opt definitions): hand-computed cases for RMSE, ė, DTW, chamfer, reach, the
// Euler rollout and its two stop rules, the DTWD protocol helpers, and the nearest-direction
// bound.
#include <doctest/doctest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "roam_learning/metrics.hpp"

namespace m = roam_host::metrics;
using m::RolloutEnd;
using m::StopRule;
using m::Trajectory;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// f(x) = -x in any dimension.
void minus_x(const double* x, double* v, int d) {
  for (int i = 0; i < d; ++i) v[i] = -x[i];
}
m::VectorField linear(int d) {
  return [d](const double* x, double* v) { minus_x(x, v, d); };
}
m::VectorField constant(std::vector<double> c) {
  return [c](const double*, double* v) {
    for (std::size_t i = 0; i < c.size(); ++i) v[i] = c[i];
  };
}

/// 1-D values laid along a direction in 2D, so point distances equal |value differences|.
Trajectory line_2d(const std::vector<double>& values) {
  const double cx = 0.6;
  const double cy = 0.8;
  Trajectory t{2, {}};
  for (double s : values) {
    t.x.push_back(cx * s);
    t.x.push_back(cy * s);
  }
  return t;
}

Trajectory random_walk(std::mt19937& rng, int dim, std::size_t n) {
  std::normal_distribution<double> step(0.0, 1.0);
  Trajectory t{dim, std::vector<double>(n * static_cast<std::size_t>(dim))};
  for (std::size_t k = 1; k < n; ++k) {
    for (int i = 0; i < dim; ++i) {
      const std::size_t at = k * static_cast<std::size_t>(dim) + static_cast<std::size_t>(i);
      t.x[at] = t.x[at - static_cast<std::size_t>(dim)] + step(rng);
    }
  }
  return t;
}

/// The full (n+1) x (m+1) matrix of dtw.m v2.1, to check the two-row version against.
double dtw_reference(const Trajectory& s, const Trajectory& t) {
  const std::size_t ns = s.size();
  const std::size_t nt = t.size();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> D((ns + 1) * (nt + 1), inf);
  auto at = [&](std::size_t i, std::size_t j) -> double& { return D[i * (nt + 1) + j]; };
  at(0, 0) = 0.0;
  for (std::size_t i = 1; i <= ns; ++i) {
    for (std::size_t j = 1; j <= nt; ++j) {
      double sq = 0.0;
      for (int c = 0; c < s.dim; ++c) {
        const double e = s.point(i - 1)[c] - t.point(j - 1)[c];
        sq += e * e;
      }
      at(i, j) = std::sqrt(sq) + std::min({at(i - 1, j), at(i, j - 1), at(i - 1, j - 1)});
    }
  }
  return at(ns, nt);
}

}  // namespace

// ---- velocity RMSE ------------------------------------------------------------------------------

TEST_CASE("velocity_rmse is the per-point RMS over dimensions (1/d), not the Euclidean norm") {
  const Trajectory pos{2, {1, 2, -3, 4}};
  SUBCASE("constant error e in 2D gives e, the Euclidean variant would give e*sqrt(2)") {
    const double e = 0.7;
    const Trajectory vel{2, {0, 0, 0, 0}};
    const double rmse = m::velocity_rmse(constant({e, e}), pos, vel);
    CHECK(rmse == doctest::Approx(e).epsilon(1e-15));
    CHECK(rmse * std::sqrt(2.0) == doctest::Approx(std::hypot(e, e)));
  }
  SUBCASE("error (3,4) at one point and none at the other") {
    // f = 0. Point 0: sqrt((9 + 16) / 2) = sqrt(12.5); point 1: 0. Mean sqrt(12.5) / 2.
    const Trajectory vel{2, {3, 4, 0, 0}};
    CHECK(m::velocity_rmse(constant({0, 0}), pos, vel) ==
          doctest::Approx(std::sqrt(12.5) / 2.0));
  }
  SUBCASE("3D: error (1,2,2) gives sqrt(9/3) = sqrt(3), the Euclidean norm 3 is sqrt(3) larger") {
    const Trajectory pos3{3, {0, 0, 0}};
    const Trajectory vel3{3, {-1, -2, -2}};
    CHECK(m::velocity_rmse(constant({0, 0, 0}), pos3, vel3) == doctest::Approx(std::sqrt(3.0)));
  }
  SUBCASE("an exact field gives 0") {
    const Trajectory vel{2, {-1, -2, 3, -4}};
    CHECK(m::velocity_rmse(linear(2), pos, vel) == 0.0);
  }
}

TEST_CASE("velocity metrics refuse non-finite fields and malformed input") {
  const Trajectory pos{2, {1, 2, 3, 4}};
  const Trajectory vel{2, {0, 0, 0, 0}};
  const m::VectorField nan_at_second = [](const double* x, double* v) {
    v[0] = x[0] > 2 ? kNaN : 0.0;
    v[1] = 0.0;
  };
  const m::VectorField forgets_y = [](const double*, double* v) { v[0] = 1.0; };
  CHECK_THROWS_WITH_AS(m::velocity_rmse(nan_at_second, pos, vel),
                       doctest::Contains("not finite at point 1"), std::domain_error);
  CHECK_THROWS_AS(m::edot(nan_at_second, pos, vel), std::domain_error);
  CHECK_THROWS_AS(m::velocity_rmse(forgets_y, pos, vel), std::domain_error);
  CHECK_THROWS_AS(m::velocity_rmse(linear(2), pos, Trajectory{2, {0, 0}}), std::invalid_argument);
  CHECK_THROWS_AS(m::velocity_rmse(linear(2), pos, Trajectory{3, {0, 0, 0}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(m::velocity_rmse(linear(2), Trajectory{2, {1, 2, 3}}, vel),
                  std::invalid_argument);
  CHECK_THROWS_AS(m::edot(linear(2), Trajectory{2, {}}, Trajectory{2, {}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(m::edot(linear(2), Trajectory{2, {1, kNaN, 3, 4}}, vel),
                  std::invalid_argument);
}

// ---- ė ------------------------------------------------------------------------------------------

TEST_CASE("edot: same direction 0, perpendicular 1, opposite 2, zero norms 0") {
  const m::VectorField east = constant({1, 0});
  auto one = [&](double vx, double vy) {
    return m::edot(east, Trajectory{2, {5, 5}}, Trajectory{2, {vx, vy}});
  };
  CHECK(one(3, 0) == doctest::Approx(0.0));
  CHECK(one(0, 2) == doctest::Approx(1.0));
  CHECK(one(-3, 0) == doctest::Approx(2.0));
  CHECK(one(1, 1) == doctest::Approx(1.0 - std::sqrt(0.5)));
  CHECK(one(0, 0) == 0.0);  // zero demo velocity: 0/0 -> 0
  CHECK(m::edot(constant({0, 0}), Trajectory{2, {5, 5}}, Trajectory{2, {1, 0}}) == 0.0);

  // The mean over points: [0, 1, 2, 0] -> 0.75.
  const Trajectory pos{2, {0, 0, 1, 1, 2, 2, 3, 3}};
  const Trajectory vel{2, {2, 0, 0, -1, -1, 0, 0, 0}};
  CHECK(m::edot(east, pos, vel) == doctest::Approx(0.75));

  // 3D, perpendicular and opposite.
  const Trajectory p3{3, {0, 0, 0, 0, 0, 0}};
  const Trajectory v3{3, {0, 0, 4, -1, 0, 0}};
  CHECK(m::edot(constant({1, 0, 0}), p3, v3) == doctest::Approx(1.5));
}

// ---- nearest-direction bound -------------------------------------------------------------------

// Points along the x axis of 2D: positions x_i, all with velocity (vx, 0).
std::pair<Trajectory, Trajectory> along_x(const std::vector<double>& xs, double vx) {
  std::pair<Trajectory, Trajectory> t{Trajectory{2, {}}, Trajectory{2, {}}};
  for (const double x : xs) {
    t.first.x.insert(t.first.x.end(), {x, 0.0});
    t.second.x.insert(t.second.x.end(), {vx, 0.0});
  }
  return t;
}
void append(std::pair<Trajectory, Trajectory>* to, const std::pair<Trajectory, Trajectory>& from) {
  to->first.x.insert(to->first.x.end(), from.first.x.begin(), from.first.x.end());
  to->second.x.insert(to->second.x.end(), from.second.x.begin(), from.second.x.end());
}
std::vector<double> spaced(int n, double step, double offset) {
  std::vector<double> xs;
  for (int i = 0; i < n; ++i) xs.push_back(offset + step * i);
  return xs;
}

TEST_CASE("nearest_direction_bound: 0 where the demonstrations agree, about 1 where they contradict") {
  // Agreeing: training and test both move +x along the same line (test states in between).
  const auto train = along_x(spaced(50, 1.0, 0.0), 2.0);
  const auto test = along_x(spaced(40, 1.1, 0.3), 0.5);
  const auto agree = m::nearest_direction_bound(train.first, train.second, test.first, test.second);
  CHECK(agree.edot == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(agree.neighbours == 1);  // every k scores 0; the first tried is kept

  // Contradicting: a second training demonstration on the same line moves −x. Whatever k, the
  // neighbours point both ways: the nearest one is right half the time (1 − cos = 0 or 2), and
  // more of them cancel (a zero sum scores 1, not edot's 0).
  auto both = train;
  append(&both, along_x(spaced(50, 1.0, 0.5), -2.0));
  const auto contra = m::nearest_direction_bound(both.first, both.second, test.first, test.second);
  CHECK(contra.edot > 0.7);
  CHECK(contra.edot < 1.3);

  // The k actually used is clamped to the moving training states; states at rest are left out
  // (training) or count 0 (test, as in edot).
  auto with_rest = train;
  append(&with_rest, along_x(spaced(10, 1.0, 0.2), 0.0));
  const auto clamped = m::nearest_direction_bound(with_rest.first, with_rest.second, test.first,
                                                  test.second, {1000});
  CHECK(clamped.neighbours == 50);
  CHECK(clamped.edot == doctest::Approx(0.0).epsilon(1e-12));
  const auto resting = along_x(spaced(5, 1.0, 0.1), 0.0);
  CHECK(m::nearest_direction_bound(both.first, both.second, resting.first, resting.second).edot == 0.0);

  // The best k: with one wrong sample among many right ones, k = 1 is wrong beside it and
  // larger k outvote it.
  auto one_wrong = train;
  append(&one_wrong, along_x({10.05}, -2.0));
  const auto near_wrong = along_x({10.06}, 1.0);
  const auto outvoted = m::nearest_direction_bound(one_wrong.first, one_wrong.second,
                                                   near_wrong.first, near_wrong.second, {1, 5});
  CHECK(outvoted.neighbours == 5);
  CHECK(outvoted.edot == doctest::Approx(0.0).epsilon(1e-12));
  CHECK(m::nearest_direction_bound(one_wrong.first, one_wrong.second, near_wrong.first,
                                   near_wrong.second, {1})
            .edot == doctest::Approx(2.0));
}

TEST_CASE("nearest_direction_bound refuses malformed input") {
  const auto train = along_x(spaced(5, 1.0, 0.0), 1.0);
  const auto test = along_x(spaced(3, 1.0, 0.5), 1.0);
  CHECK_THROWS_AS(m::nearest_direction_bound(train.first, train.second, test.first, test.second, {}),
                  std::invalid_argument);
  CHECK_THROWS_AS(m::nearest_direction_bound(train.first, train.second, test.first, test.second, {0}),
                  std::invalid_argument);
  const auto still = along_x(spaced(5, 1.0, 0.0), 0.0);
  CHECK_THROWS_AS(m::nearest_direction_bound(still.first, still.second, test.first, test.second),
                  std::invalid_argument);
  const Trajectory three{3, {0, 0, 0}};
  CHECK_THROWS_AS(m::nearest_direction_bound(train.first, train.second, three, three), std::invalid_argument);
  Trajectory bad = test.first;
  bad.x[1] = kNaN;
  CHECK_THROWS_AS(m::nearest_direction_bound(train.first, train.second, bad, test.second),
                  std::invalid_argument);
  CHECK_THROWS_AS(m::nearest_direction_bound(train.first, train.second, Trajectory{2, {}}, Trajectory{2, {}}),
                  std::invalid_argument);
}

// ---- DTW ----------------------------------------------------------------------------------------

TEST_CASE("dtw_distance: hand-computed cases") {
  SUBCASE("identical sequences cost 0") {
    const Trajectory a{2, {0, 0, 1, 2, 3, -1, 4, 4}};
    CHECK(m::dtw_distance(a, a) == 0.0);
  }
  SUBCASE("duplicated samples cost 0") {
    CHECK(m::dtw_distance(line_2d({0, 1, 2}), line_2d({0, 0, 1, 2, 2, 2})) ==
          doctest::Approx(0.0));
  }
  SUBCASE("shifted by one: [0,1,2] vs [1,2,3] costs 2") {
    // d = [1 2 3; 0 1 2; 1 0 1] -> D rows [1 3 6], [1 2 4], [2 1 2].
    CHECK(m::dtw_distance(line_2d({0, 1, 2}), line_2d({1, 2, 3})) == doctest::Approx(2.0));
  }
  SUBCASE("a single point against a sequence sums the distances") {
    CHECK(m::dtw_distance(line_2d({0}), line_2d({1, 2, 3})) == doctest::Approx(6.0));
  }
  SUBCASE("2D matrix case") {
    // a = (0,0),(1,1); b = (0,1),(1,0),(1,1): d = [1 1 √2; 1 1 0], D = [1 2 2+√2; 2 2 2].
    const Trajectory a{2, {0, 0, 1, 1}};
    const Trajectory b{2, {0, 1, 1, 0, 1, 1}};
    CHECK(m::dtw_distance(a, b) == doctest::Approx(2.0));
  }
  SUBCASE("Q. Wang's demo_dtw.m signals: s = [2 3 5], t = [1 1 2 3 3 5 5 6 6 7 8 9] cost 13") {
    // Every t is matched at least once at >= its nearest-s distance: 1+1+0+0+0+0+0+1+1+2+3+4.
    const Trajectory s = line_2d({2, 3, 5});
    const Trajectory t = line_2d({1, 1, 2, 3, 3, 5, 5, 6, 6, 7, 8, 9});
    CHECK(m::dtw_distance(s, t) == doctest::Approx(13.0));
    CHECK(m::dtw_distance(t, s) == doctest::Approx(13.0));
  }
  SUBCASE("unnormalised: it grows with the length") {
    CHECK(m::dtw_distance(line_2d({0, 0, 0, 0}), line_2d({1, 1, 1, 1})) == doctest::Approx(4.0));
  }
}

TEST_CASE("dtw_distance: symmetric, and equal to the full-matrix dtw.m on random walks") {
  std::mt19937 rng(7);
  for (int dim : {2, 3}) {
    for (int trial = 0; trial < 5; ++trial) {
      const Trajectory a = random_walk(rng, dim, 20 + static_cast<std::size_t>(trial) * 13);
      const Trajectory b = random_walk(rng, dim, 35 - static_cast<std::size_t>(trial) * 3);
      const double ab = m::dtw_distance(a, b);
      CHECK(ab == m::dtw_distance(b, a));  // bit for bit
      CHECK(ab == doctest::Approx(dtw_reference(a, b)).epsilon(1e-13));
    }
  }
  CHECK_THROWS_AS(m::dtw_distance(Trajectory{2, {0, 0}}, Trajectory{3, {0, 0, 0}}),
                  std::invalid_argument);
  CHECK_THROWS_AS(m::dtw_distance(Trajectory{2, {}}, Trajectory{2, {0, 0}}),
                  std::invalid_argument);
}

TEST_CASE("dtw_distance: 3000 x 1000 random walks in two rows of memory, quickly") {
  std::mt19937 rng(11);
  const Trajectory a = random_walk(rng, 2, 3000);
  const Trajectory b = random_walk(rng, 2, 1000);
  const auto t0 = std::chrono::steady_clock::now();
  const double ab = m::dtw_distance(a, b);
  const double ba = m::dtw_distance(b, a);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(std::isfinite(ab));
  CHECK(ab > 0.0);
  CHECK(ab == ba);
  CHECK(seconds < 2.0);
}

// ---- chamfer, reached ---------------------------------------------------------------------------

TEST_CASE("chamfer_distance: symmetric mean nearest-neighbour distance") {
  // a -> b: 1, √2; b -> a: 1; (1 + √2 + 1) / 3.
  const Trajectory a{2, {0, 0, 1, 0}};
  const Trajectory b{2, {0, 1}};
  CHECK(m::chamfer_distance(a, b) == doctest::Approx((2.0 + std::sqrt(2.0)) / 3.0));
  CHECK(m::chamfer_distance(b, a) == doctest::Approx(m::chamfer_distance(a, b)));
  CHECK(m::chamfer_distance(a, a) == 0.0);
  // Not DTW: duplicates and order do not matter.
  CHECK(m::chamfer_distance(line_2d({0, 1, 2}), line_2d({2, 2, 1, 0})) == 0.0);
}

TEST_CASE("reached: the first point within the radius, inclusive") {
  const Trajectory t{2, {3, 0, 1, 0, 0.5, 0}};
  const m::Reach r = m::reached(t, {0, 0}, 1.0);
  CHECK(r.reached);
  CHECK(r.first_index == 1);
  CHECK(m::reached(t, {0, 0}, 0.5).first_index == 2);
  CHECK_FALSE(m::reached(t, {0, 0}, 0.1).reached);
  CHECK(m::reached(t, {3, 0}, 0.0).first_index == 0);
  CHECK_THROWS_AS(m::reached(t, {0, 0, 0}, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(m::reached(t, {0, 0}, -1.0), std::invalid_argument);
}

// ---- rollouts -----------------------------------------------------------------------------------

TEST_CASE("rollout of f(x) = -x from (1,0) follows (1 - dt)^k and stops at the first slow point") {
  const double dt = 0.01;
  const m::Rollout r = m::rollout(linear(2), {1.0, 0.0}, dt, 3000, 0.1);
  // ‖v_k‖ = 0.99^k < 0.1 first at k = 230 (ln 0.1 / ln 0.99 = 229.1): 231 points, start included.
  REQUIRE(r.path.size() == 231);
  CHECK(r.end == RolloutEnd::converged);
  CHECK(r.path.dim == 2);
  CHECK(r.velocity.size() == r.path.size());
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    const double expected = std::pow(1.0 - dt, static_cast<double>(k));
    CHECK(r.path.point(k)[0] == doctest::Approx(expected).epsilon(1e-12));
    CHECK(r.path.point(k)[1] == 0.0);
    CHECK(r.velocity.point(k)[0] == -r.path.point(k)[0]);
  }
  CHECK(r.path.point(229)[0] >= 0.1);  // the point before was still fast
  CHECK(r.path.point(230)[0] < 0.1);   // the slow point is the last one
  CHECK(r.fault_state.empty());
}

TEST_CASE("rollout stop rules: Euclidean speed vs ds-opt's four componentwise-slow velocities") {
  const m::VectorField f = linear(2);
  // From (1,1): ‖v_k‖ = √2·0.99^k < 0.1 first at k = 264 (263.6).
  const m::Rollout euclid = m::rollout(f, {1.0, 1.0}, 0.01, 3000, 0.1, StopRule::speed);
  CHECK(euclid.path.size() == 265);
  CHECK(euclid.end == RolloutEnd::converged);
  // Simulation.m: every |v_j,c| < 0.1 for j = k-3..k, i.e. 0.99^(k-3) < 0.1: k - 3 = 230.
  const m::Rollout dsopt = m::rollout(f, {1.0, 1.0}, 0.01, 3000, 0.1, StopRule::ds_opt);
  CHECK(dsopt.path.size() == 234);
  CHECK(dsopt.end == RolloutEnd::converged);
  CHECK(dsopt.path.point(233)[0] == doctest::Approx(std::pow(0.99, 233.0)).epsilon(1e-12));
}

TEST_CASE("rollout step limits: max_steps steps (speed), Simulation.m's i_max - 1 points") {
  const m::VectorField drift = constant({1.0, 0.5});
  const m::Rollout speed = m::rollout(drift, {0.0, 0.0}, 0.1, 10, 0.1);
  CHECK(speed.path.size() == 11);
  CHECK(speed.end == RolloutEnd::step_limit);
  CHECK(speed.path.point(10)[0] == doctest::Approx(1.0));
  CHECK(m::rollout(drift, {0.0, 0.0}, 0.1, 0, 0.1).path.size() == 1);

  const m::Rollout dsopt = m::rollout(drift, {0.0, 0.0}, 0.01, 3000, 0.1, StopRule::ds_opt);
  CHECK(dsopt.path.size() == 2999);
  CHECK(dsopt.end == RolloutEnd::step_limit);
  // `i > 3 &&` guards the i_max test too: never fewer than 4 points.
  CHECK(m::rollout(drift, {0.0, 0.0}, 0.01, 2, 0.1, StopRule::ds_opt).path.size() == 4);
  // Stop speed 0 never stops early.
  CHECK(m::rollout(linear(2), {1.0, 0.0}, 0.01, 50, 0.0).path.size() == 51);
  // A start already at rest stops at once (speed) or after the four velocities (ds_opt).
  CHECK(m::rollout(linear(2), {0.0, 0.0}, 0.01, 50, 0.1).path.size() == 1);
  CHECK(m::rollout(linear(2), {0.0, 0.0}, 0.01, 50, 0.1, StopRule::ds_opt).path.size() == 4);
}

TEST_CASE("rollout ends at a non-finite field value and reports it") {
  // NaN once x < 0.5: from x = 1 with dt 0.1, x_k = 0.9^k, and 0.9^7 = 0.478 is the first bad state.
  const m::VectorField holes = [](const double* x, double* v) {
    v[0] = x[0] < 0.5 ? kNaN : -x[0];
    v[1] = 0.0;
  };
  const m::Rollout r = m::rollout(holes, {1.0, 0.0}, 0.1, 100, 0.0);
  CHECK(r.end == RolloutEnd::non_finite);
  CHECK(r.path.size() == 7);
  CHECK(r.velocity.size() == 7);
  REQUIRE(r.fault_state.size() == 2);
  CHECK(r.fault_state[0] == doctest::Approx(std::pow(0.9, 7.0)));
  for (double value : r.velocity.x) CHECK(std::isfinite(value));

  const m::Rollout at_start = m::rollout(holes, {0.0, 0.0}, 0.1, 100, 0.0);
  CHECK(at_start.end == RolloutEnd::non_finite);
  CHECK(at_start.path.size() == 0);

  // Blow-up: finite field values whose Euler step overflows.
  const m::VectorField explode = [](const double* x, double* v) {
    v[0] = 1e300 * (1.0 + std::fabs(x[0]));
    v[1] = 0.0;
  };
  const m::Rollout boom = m::rollout(explode, {1.0, 0.0}, 0.1, 100, 0.0);
  CHECK(boom.end == RolloutEnd::non_finite);
  CHECK(boom.path.size() >= 1);
  for (double value : boom.path.x) CHECK(std::isfinite(value));
  CHECK(std::string(m::to_string(boom.end)) == "non-finite field");

  CHECK_THROWS_AS(m::rollout(holes, {1.0, kNaN}, 0.1, 10, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(m::rollout(holes, {1.0, 0.0}, 0.0, 10, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(m::rollout(holes, {1.0, 0.0}, 0.1, -1, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(m::rollout(holes, {}, 0.1, 10, 0.0), std::invalid_argument);
}

TEST_CASE("rollout_lockstep: every start runs until all pass the stop test") {
  // From (1,0) alone: 231 points; from (2,0): 2·0.99^k < 0.1 first at k = 299.
  const Trajectory starts{2, {1.0, 0.0, 2.0, 0.0}};
  const std::vector<m::Rollout> rs = m::rollout_lockstep(linear(2), starts, 0.01, 3000, 0.1);
  REQUIRE(rs.size() == 2);
  CHECK(rs[0].path.size() == 300);
  CHECK(rs[1].path.size() == 300);
  CHECK(rs[0].end == RolloutEnd::converged);
  CHECK(rs[1].end == RolloutEnd::converged);
  CHECK(rs[0].path.point(299)[0] == doctest::Approx(std::pow(0.99, 299.0)).epsilon(1e-12));

  // A start whose field fails does not hold the others.
  const m::VectorField left_fails = [](const double* x, double* v) {
    v[0] = x[0] < 0 ? kNaN : -x[0];
    v[1] = -x[1];
  };
  const Trajectory mixed{2, {1.0, 0.0, -1.0, 0.0}};
  const std::vector<m::Rollout> ms = m::rollout_lockstep(left_fails, mixed, 0.01, 3000, 0.1);
  CHECK(ms[0].path.size() == 231);
  CHECK(ms[0].end == RolloutEnd::converged);
  CHECK(ms[1].end == RolloutEnd::non_finite);
  CHECK(ms[1].path.size() == 0);
}

TEST_CASE("rollout_table: rows t, x, v with t = k dt; header names") {
  const double dt = 0.25;
  const m::Rollout r = m::rollout(linear(3), {1.0, 2.0, -4.0}, dt, 2, 0.0);
  const roam_host::NumberTable table = m::rollout_table(r, dt);
  CHECK(table.columns == 7);
  REQUIRE(table.rows() == 3);
  CHECK(table.row(2)[0] == 0.5);
  CHECK(table.row(1)[1] == 0.75);  // 1 - 0.25
  CHECK(table.row(1)[4] == -0.75);
  CHECK(table.row(2)[3] == -4.0 * 0.75 * 0.75);
  CHECK(m::rollout_header(2) == std::vector<std::string>{"t", "x", "y", "vx", "vy"});
  CHECK(m::rollout_header(3) ==
        std::vector<std::string>{"t", "x", "y", "z", "vx", "vy", "vz"});
  CHECK(m::rollout_header(4).size() == 9);
}

// ---- DTWD protocol ------------------------------------------------------------------------------

TEST_CASE("dtwd_from_demo: rollout from sample 20, DTW against the whole demo") {
  // A demo that follows f = -x exactly: x_k = 0.99^k (k = 0..499), as Euler with dt 0.01 gives.
  Trajectory demo{2, {}};
  for (int k = 0; k < 500; ++k) {
    demo.x.push_back(std::pow(0.99, k));
    demo.x.push_back(0.0);
  }
  const m::Dtwd r = m::dtwd_from_demo(linear(2), demo);
  // ds_opt stop: 0.99^(k-3) < 0.1 at k = 233, so the rollout covers demo samples 19..233.
  REQUIRE(r.rollout.path.size() == 233 - 19 + 1);
  CHECK(r.rollout.path.point(0)[0] == demo.point(19)[0]);
  // Optimal warping: demo samples 0..18 wait on the rollout's first point and 234..499 on its
  // last; the rest match exactly. Each term is the nearest-point lower bound, so it is the DTW.
  double head = 0.0;
  for (int k = 0; k < 19; ++k) head += std::pow(0.99, k) - std::pow(0.99, 19);
  double tail = 0.0;
  for (int k = 234; k < 500; ++k) tail += std::pow(0.99, 233) - std::pow(0.99, k);
  CHECK(r.value == doctest::Approx(head + tail).epsilon(1e-9));
  CHECK(head > 1.0);  // so "the demo from sample 20" (tail only) would be clearly different
  CHECK(r.value == m::dtw_distance(r.rollout.path, demo));

  CHECK_THROWS_AS(m::dtwd_from_demo(linear(2), Trajectory{2, {1, 1, 2, 2}}),
                  std::invalid_argument);
  const m::VectorField broken = [](const double*, double* v) { v[0] = v[1] = kNaN; };
  const m::Dtwd nan = m::dtwd_from_demo(broken, demo);
  CHECK(std::isnan(nan.value));
  CHECK(nan.rollout.end == RolloutEnd::non_finite);
}

TEST_CASE("dtwd_split: one lock-step simulation for the split, one DTW per demo") {
  Trajectory near{2, {}};
  Trajectory far{2, {}};
  for (int k = 0; k < 100; ++k) {
    near.x.insert(near.x.end(), {std::pow(0.99, k), 0.0});
    far.x.insert(far.x.end(), {0.0, 3.0 * std::pow(0.99, k)});
  }
  const std::vector<m::Dtwd> rs = m::dtwd_split(linear(2), {near, far});
  REQUIRE(rs.size() == 2);
  CHECK(rs[0].rollout.path.size() == rs[1].rollout.path.size());
  CHECK(rs[0].rollout.path.size() > m::dtwd_from_demo(linear(2), near).rollout.path.size());
  CHECK(rs[0].value == m::dtw_distance(rs[0].rollout.path, near));
  CHECK(rs[1].value == m::dtw_distance(rs[1].rollout.path, far));
  CHECK_THROWS_AS(m::dtwd_split(linear(2), {}), std::invalid_argument);
  CHECK_THROWS_AS(m::dtwd_split(linear(2), {near, Trajectory{3, {0, 0, 0}}}),
                  std::invalid_argument);
}
