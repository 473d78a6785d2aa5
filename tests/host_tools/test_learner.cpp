// The motion learner (roam_learning/learner.hpp) on synthetic demonstrations built here (a
// branching set like LASA's Multi_Models, 3D helices, degenerate sets) and on the real LASA
// handwriting shapes. Each LASA shape is learned once (demos 1–4, subsample 2, seed 1: the
// lasa-bench protocol) and shared by the test cases below.
#include <doctest/doctest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "host_checks.hpp"
#include "roam_demonstrations/demonstrations.hpp"
#include "roam_learning/learner.hpp"
#include "roam_schema/errors.hpp"
#include "roam_schema/model.hpp"

namespace fs = std::filesystem;
using roam_host::Demonstration;
using roam_host::DemonstrationSet;
using roam_host::InputError;
using roam_host::LearnOptions;
using roam_host::ModelData;

using namespace roam_test;  // host_checks.hpp: error_of, contains, read_bytes, …

namespace {

constexpr double kPi = 3.14159265358979323846;

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

const char* const kAllShapes[] = {
    "Angle",     "BendedLine", "CShape", "DoubleBendedLine", "GShape",         "heee",
    "JShape",    "JShape_2",   "Khamesh", "Leaf_1",          "Leaf_2",         "Line",
    "LShape",    "NShape",     "PShape", "RShape",           "Saeghe",         "Sharpc",
    "Sine",      "Snake",      "Spoon",  "Sshape",           "Trapezoid",      "Worm",
    "WShape",    "Zshape",     "Multi_Models_1", "Multi_Models_2", "Multi_Models_3", "Multi_Models_4"};

// ---- data ------------------------------------------------------------------------------------

struct LearnedShape {
  std::string path;
  DemonstrationSet train;  // demos 1–4, subsample 2
  ModelData model;
  // Demos 1–7, subsample 2 (loaded when first asked for).
  const DemonstrationSet& all() const {
    if (all_.demos.empty()) all_ = roam_host::load_lasa(path, {}, 2);
    return all_;
  }

 private:
  mutable DemonstrationSet all_;
};

// Learned once per process and shared.
const LearnedShape& lasa(const std::string& name) {
  static std::map<std::string, LearnedShape> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    LearnedShape s;
    s.path = (lasa_dir() / (name + ".mat")).string();
    s.train = roam_host::load_lasa(s.path, {1, 2, 3, 4}, 2);
    s.model = roam_host::learn_model(s.train, LearnOptions{});
    it = cache.emplace(name, std::move(s)).first;
  }
  return it->second;
}

// A demonstration along path(σ), σ ∈ [0, 1], n samples over `duration` seconds, decelerating to
// rest at the end (σ = 1 − (1 − τ)²); velocities are forward differences and the last one is
// zero, as in LASA.
template <int D, typename Path>
Demonstration make_demo(Path path, int n, double duration) {
  Demonstration d;
  std::vector<Vec<D>> p;
  for (int i = 0; i < n; ++i) {
    const double tau = double(i) / double(n - 1);
    const double sigma = 1 - (1 - tau) * (1 - tau);
    p.push_back(path(sigma));
    d.t.push_back(duration * tau);
  }
  for (int i = 0; i < n; ++i) {
    const Vec<D> v = i + 1 < n ? Vec<D>((p[std::size_t(i + 1)] - p[std::size_t(i)]) / (d.t[std::size_t(i + 1)] - d.t[std::size_t(i)]))
                               : Vec<D>::Zero();
    for (int j = 0; j < D; ++j) {
      d.position.push_back(p[std::size_t(i)][j]);
      d.velocity.push_back(v[j]);
    }
  }
  return d;
}

// Two long branches (from the upper and the lower right, converging) that merge at (15, 0)
// into a short common trunk ending at the attractor (0, 0): Multi_Models in miniature. Demos
// 0–2 take branch A (upper, left quickly: 35 % of the path), 3–5 branch B (lower, slowly:
// 70 %), so that the branches are neighbours and their mean sequence values interleave: a
// hierarchy that follows the sequence order alone (a chain) sends one branch through the other.
DemonstrationSet branching_set() {
  DemonstrationSet set;
  set.dimension = 2;
  set.source = "branching.csv";
  for (int branch = 0; branch < 2; ++branch) {
    for (int i = 0; i < 3; ++i) {
      const double side = branch == 0 ? 1.0 : -1.0;
      const double split = branch == 0 ? 0.35 : 0.7;
      const double offset = 1.2 * (i - 1);
      const Vec<2> start(60 + offset, side * (8 + offset));
      const Vec<2> merge(15, 0);
      const auto path = [=](double s) -> Vec<2> {
        if (s < split) return start + (s / split) * (merge - start);
        const double u = (s - split) / (1 - split);
        return Vec<2>(15 * (1 - u), 0.4 * offset * std::sin(kPi * u));
      };
      set.demos.push_back(make_demo<2>(path, 300, 2.5));
    }
  }
  return set;
}

// `set` as a CSV file with velocity columns, as `roam learn --csv` reads it.
void write_csv(const DemonstrationSet& set, const fs::path& file) {
  std::ofstream csv(file);
  csv.precision(17);
  csv << "demo,t,x,y,vx,vy\n";
  for (std::size_t di = 0; di < set.demos.size(); ++di) {
    const auto& d = set.demos[di];
    for (std::size_t i = 0; i < d.size(); ++i) {
      csv << di + 1 << ',' << d.t[i] << ',' << d.position[2 * i] << ',' << d.position[2 * i + 1] << ','
          << d.velocity[2 * i] << ',' << d.velocity[2 * i + 1] << '\n';
    }
  }
}

// Four helices winding down into (5, −3, 2).
DemonstrationSet helix_set() {
  DemonstrationSet set;
  set.dimension = 3;
  set.source = "helices.csv";
  for (int i = 0; i < 4; ++i) {
    const double phase = kPi / 2 * i;
    const double radius = 14 + i;
    const auto path = [=](double s) -> Vec<3> {
      const double r = radius * (1 - s);
      const double a = phase + 2 * kPi * 1.25 * s;
      return Vec<3>(5 + r * std::cos(a), -3 + r * std::sin(a), 2 + 30 * (1 - s));
    };
    set.demos.push_back(make_demo<3>(path, 400, 3.0));
  }
  return set;
}

// ---- model geometry --------------------------------------------------------------------------

template <int D>
Vec<D> center(const ModelData& m, int k) {
  return Eigen::Map<const Vec<D>>(&m.centers[std::size_t(k * D)]);
}
template <int D>
Vec<D> local_attractor(const ModelData& m, int k) {
  return Eigen::Map<const Vec<D>>(&m.local_attractor[std::size_t(k * D)]);
}
template <int D>
Vec<D> to_physical(const ModelData& m, const Vec<D>& xn) {
  return Eigen::Map<const Vec<D>>(m.position_mean.data()) +
         Eigen::Map<const Vec<D>>(m.position_scale.data()).cwiseProduct(xn);
}
template <int D>
Vec<D> to_normalized(const ModelData& m, const Vec<D>& x) {
  return (x - Eigen::Map<const Vec<D>>(m.position_mean.data()))
      .cwiseQuotient(Eigen::Map<const Vec<D>>(m.position_scale.data()));
}
template <int D>
Vec<D> physical_attractor(const ModelData& m) {
  const auto a = m.physical_attractor();
  return Eigen::Map<const Vec<D>>(a.data());
}

template <int D>
int nearest_center(const ModelData& m, const Vec<D>& xn) {
  int best = 0;
  for (int k = 1; k < m.cluster_count; ++k) {
    if ((xn - center<D>(m, k)).squaredNorm() < (xn - center<D>(m, best)).squaredNorm()) best = k;
  }
  return best;
}

// Signed distance of y to the mid-plane of centers a and b, positive on b's side.
template <int D>
double plane_distance(const Vec<D>& a, const Vec<D>& b, const Vec<D>& y) {
  return (y - 0.5 * (a + b)).dot((b - a).normalized());
}

int root_of(const ModelData& m) {
  int root = -1, roots = 0;
  for (int k = 0; k < m.cluster_count; ++k) {
    if (m.parent[std::size_t(k)] == -1) {
      root = k;
      ++roots;
    }
  }
  return roots == 1 ? root : -1;
}

// The chain from k to the root (k first); empty when it does not end at the root.
std::vector<int> chain_to_root(const ModelData& m, int k) {
  std::vector<int> chain;
  for (int at = k; at != -1; at = m.parent[std::size_t(at)]) {
    if (at < -1 || at >= m.cluster_count || int(chain.size()) > m.cluster_count) return {};
    chain.push_back(at);
  }
  return chain;
}

// The tree: one root, every parent chain ends there (no cycles).
void check_tree(const ModelData& m) {
  REQUIRE(int(m.parent.size()) == m.cluster_count);
  CHECK(root_of(m) >= 0);
  for (int k = 0; k < m.cluster_count; ++k) {
    CAPTURE(k);
    CHECK_FALSE(chain_to_root(m, k).empty());
  }
}

// The convergence invariant: every cluster's local attractor lies on its parent's side of
// their mid-plane, strictly inside every other half-space of its own cell and inside its ball;
// the root's is the attractor, inside the root's cell. Returns the smallest slack found
// (normalized units) for the report.
template <int D>
double check_local_attractors(const ModelData& m, const std::string& name) {
  CAPTURE(name);
  const int root = root_of(m);
  REQUIRE(root >= 0);
  const Vec<D> attractor = Eigen::Map<const Vec<D>>(m.attractor.data());
  CHECK((local_attractor<D>(m, root) - attractor).norm() == 0.0);
  double least = std::numeric_limits<double>::infinity();
  for (int k = 0; k < m.cluster_count; ++k) {
    const int p = m.parent[std::size_t(k)];
    const Vec<D> a = local_attractor<D>(m, k);
    const Vec<D> ck = center<D>(m, k);
    CAPTURE(k);
    CAPTURE(p);
    if (p >= 0) {
      const double across = plane_distance<D>(ck, center<D>(m, p), a);
      CHECK(across > 0.0);
      least = std::min(least, across);
    }
    for (int j = 0; j < m.cluster_count; ++j) {
      if (j == k || j == p) continue;
      CAPTURE(j);
      const double inside = -plane_distance<D>(ck, center<D>(m, j), a);
      CHECK(inside > 0.0);
      least = std::min(least, inside);
    }
    CHECK((a - ck).norm() < m.region_radius);
  }
  return least;
}

// Mean sequence value (i / n) of the moving samples nearest to each center.
template <int D>
std::vector<double> mean_sequence(const ModelData& m, const DemonstrationSet& set) {
  std::vector<double> sum(std::size_t(m.cluster_count), 0.0);
  std::vector<int> count(std::size_t(m.cluster_count), 0);
  for (const auto& d : set.demos) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (!(Eigen::Map<const Vec<D>>(&d.velocity[i * D]).norm() > 0)) continue;
      const int k = nearest_center<D>(m, to_normalized<D>(m, Eigen::Map<const Vec<D>>(&d.position[i * D])));
      sum[std::size_t(k)] += double(i) / double(d.size());
      ++count[std::size_t(k)];
    }
  }
  for (std::size_t k = 0; k < sum.size(); ++k) sum[k] = count[k] ? sum[k] / count[k] : 0.0;
  return sum;
}

// ---- rollouts --------------------------------------------------------------------------------

struct Rollout {
  bool reached = false;
  int steps = 0;
  // Moves from a cluster into one that is not an ancestor of it: the field must never make
  // them (`bad`); an Euler step may still jump across a thin wall layer (`overshoots`: the same
  // step in 100 substeps stays out of non-ancestors).
  int bad_transitions = 0;
  int overshoots = 0;
  bool finite = true;
};

template <int D>
bool is_ancestor_or_self(const ModelData& m, int ancestor, int k) {
  const auto chain = chain_to_root(m, k);
  return std::find(chain.begin(), chain.end(), ancestor) != chain.end();
}

// Whether Euler from x over dt in `substeps` substeps enters a non-ancestor of `cluster`.
template <int D>
bool leaves_badly(const ModelData& m, Vec<D> x, int cluster, double dt, int substeps) {
  const auto view = m.view<D>();
  for (int i = 0; i < substeps; ++i) {
    const auto s = roam::evaluate_learned(view, x);
    if ((s.status & roam::kInfoOutsideRegions) == 0 && s.cluster != cluster) {
      if (!is_ancestor_or_self<D>(m, s.cluster, cluster)) return true;
      cluster = s.cluster;
    }
    x += (dt / substeps) * s.velocity;
  }
  return false;
}

// Euler, dt = 0.01, at most 3000 steps; reached = within `tolerance` of the attractor.
template <int D>
Rollout roll_out(const ModelData& m, Vec<D> x, double tolerance = 1.0) {
  const double dt = 0.01;
  const auto view = m.view<D>();
  const Vec<D> attractor = physical_attractor<D>(m);
  Rollout r;
  int cluster = -1;
  Vec<D> previous = x;
  for (r.steps = 0; r.steps < 3000; ++r.steps) {
    if ((x - attractor).norm() <= tolerance) {
      r.reached = true;
      return r;
    }
    const auto s = roam::evaluate_learned(view, x);
    if (!s.ok() || !roam::math::all_finite(s.velocity)) {
      r.finite = false;
      return r;
    }
    if ((s.status & roam::kInfoOutsideRegions) == 0) {
      if (cluster >= 0 && s.cluster != cluster && !is_ancestor_or_self<D>(m, s.cluster, cluster)) {
        if (leaves_badly<D>(m, previous, cluster, dt, 100)) {
          ++r.bad_transitions;
        } else {
          ++r.overshoots;
        }
      }
      cluster = s.cluster;
    }
    previous = x;
    x += dt * s.velocity;
  }
  r.reached = (x - attractor).norm() <= tolerance;
  return r;
}

// `count` seeded random starts, uniform over the union of the regions of influence.
template <int D>
std::vector<Vec<D>> random_starts(const ModelData& m, int count, std::uint64_t seed) {
  Vec<D> lo = Vec<D>::Constant(1e300), hi = -lo;
  for (int k = 0; k < m.cluster_count; ++k) {
    lo = lo.cwiseMin(center<D>(m, k) - Vec<D>::Constant(m.region_radius));
    hi = hi.cwiseMax(center<D>(m, k) + Vec<D>::Constant(m.region_radius));
  }
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec<D>> out;
  while (int(out.size()) < count) {
    Vec<D> xn;
    for (int j = 0; j < D; ++j) xn[j] = lo[j] + u(rng) * (hi[j] - lo[j]);
    if ((xn - center<D>(m, nearest_center<D>(m, xn))).norm() > m.region_radius) continue;
    out.push_back(to_physical<D>(m, xn));
  }
  return out;
}

template <int D>
std::vector<Vec<D>> demo_starts(const DemonstrationSet& set) {
  std::vector<Vec<D>> out;
  for (const auto& d : set.demos) out.push_back(Eigen::Map<const Vec<D>>(d.position.data()));
  return out;
}

// Every start converges, never faults and never enters a non-ancestor cluster.
struct RolloutStats {
  int worst_steps = 0, overshoots = 0;
};

template <int D>
void check_rollouts(const ModelData& m, const std::vector<Vec<D>>& starts, const std::string& what,
                    double tolerance = 1.0, RolloutStats* stats = nullptr) {
  int reached = 0, bad = 0;
  for (const Vec<D>& x : starts) {
    const Rollout r = roll_out<D>(m, x, tolerance);
    CAPTURE(what);
    CAPTURE(x.transpose());
    CHECK(r.finite);
    CHECK(r.reached);
    reached += r.reached ? 1 : 0;
    bad += r.bad_transitions;
    if (stats) {
      stats->worst_steps = std::max(stats->worst_steps, r.steps);
      stats->overshoots += r.overshoots;
    }
  }
  CAPTURE(what);
  CHECK(reached == int(starts.size()));
  CHECK(bad == 0);
}

}  // namespace

// ---- normalization, determinism, options ----------------------------------------------------

TEST_CASE("learner: the normalization is the mean and standard deviation of all positions") {
  // Synthetic from CSV, subsampled by 7 (the last sample dropped), and LASA Angle.
  const fs::path dir = scratch_directory("normalization");
  write_csv(branching_set(), dir / "branching.csv");
  const DemonstrationSet csv = roam_host::load_demonstration_csv((dir / "branching.csv").string(), 7);
  const ModelData csv_model = roam_host::learn_model(csv, LearnOptions{});
  fs::remove_all(dir);
  for (const auto& [p, model] : {std::pair{&csv, &csv_model}, {&lasa("Angle").train, &lasa("Angle").model}}) {
    const DemonstrationSet& set = *p;
    const ModelData& m = *model;
    CAPTURE(set.source);
    double n = 0;
    Vec<2> sum = Vec<2>::Zero(), end = Vec<2>::Zero();
    for (const auto& d : set.demos) {
      for (std::size_t i = 0; i < d.size(); ++i) sum += Eigen::Map<const Vec<2>>(&d.position[2 * i]);
      // The demonstration's end before subsampling (its target), else its last sample.
      end += d.end_position.size() == 2 ? Vec<2>(Eigen::Map<const Vec<2>>(d.end_position.data()))
                                        : Vec<2>(Eigen::Map<const Vec<2>>(&d.position[2 * (d.size() - 1)]));
      n += double(d.size());
    }
    const Vec<2> mean = sum / n;
    Vec<2> var = Vec<2>::Zero();
    for (const auto& d : set.demos) {
      for (std::size_t i = 0; i < d.size(); ++i) {
        var += (Eigen::Map<const Vec<2>>(&d.position[2 * i]) - mean).cwiseAbs2();
      }
    }
    const Vec<2> sd = (var / n).cwiseSqrt();  // population standard deviation per axis
    const double rms_sd = std::sqrt(sd.squaredNorm() / 2.0);  // one scale for both axes
    for (int j = 0; j < 2; ++j) {
      CHECK(m.position_mean[std::size_t(j)] == doctest::Approx(mean[j]).epsilon(1e-10).scale(sd[j]));
      CHECK(m.position_scale[std::size_t(j)] == doctest::Approx(rms_sd).epsilon(1e-9));
    }
    const Vec<2> a = physical_attractor<2>(m);
    const Vec<2> expected = end / double(set.demos.size());
    CHECK((a - expected).norm() < 1e-9 * sd.norm());
    // The model is at rest exactly there.
    CHECK(roam::evaluate_learned(m.view<2>(), a).velocity.norm() < 1e-9);
    CHECK(m.training.data_hash == set.hash());
    CHECK(m.training.source == set.source);
  }
  // Both end at (0, 0); subsampling dropped that last sample, the attractor stays there.
  CHECK(csv.demos[0].size() == 43);
  CHECK(physical_attractor<2>(csv_model).norm() < 1e-9);
  CHECK(physical_attractor<2>(lasa("Angle").model).norm() < 1e-9);
  CHECK(physical_attractor<2>(lasa("Multi_Models_2").model).norm() < 1e-9);
}

TEST_CASE("learner: a flat demonstration set gets a positive scale on the constant axis") {
  DemonstrationSet set;
  set.source = "flat.csv";
  for (int i = 0; i < 3; ++i) {
    set.demos.push_back(make_demo<2>([i](double s) { return Vec<2>(40.0 * (1 - s) + i, 2.0); }, 200, 2.0));
  }
  // Isotropic (default): the constant axis shares the moving one's scale.
  const ModelData m = roam_host::learn_model(set, LearnOptions{});
  CHECK(m.position_scale[1] == m.position_scale[0]);
  CHECK(m.position_scale[0] > 1.0);
  CHECK(roam::model_is_valid(m.view<2>()));
  check_rollouts<2>(m, demo_starts<2>(set), "flat");
  // Per axis: the constant axis keeps a small positive scale.
  LearnOptions per_axis;
  per_axis.isotropic_scale = false;
  const ModelData q = roam_host::learn_model(set, per_axis);
  CHECK(q.position_scale[1] == doctest::Approx(1e-3 * q.position_scale[0]));
  CHECK(roam::model_is_valid(q.view<2>()));
  check_rollouts<2>(q, demo_starts<2>(set), "flat, per axis");
}

TEST_CASE("learner: isotropic scaling keeps a start off the data's thin axis near the data") {
  // Demonstrations spread 20 along x but only ±0.5 along y; a start 2 off in y is 4 per-axis
  // standard deviations away (outside the regions), yet close in the workspace's geometry.
  DemonstrationSet set;
  set.source = "thin.csv";
  for (int i = 0; i < 3; ++i) {
    const double y = 0.5 * double(i - 1);
    set.demos.push_back(make_demo<2>([y](double s) { return Vec<2>(20.0 * (1 - s), y * (1 - s)); }, 200, 2.0));
  }
  LearnOptions per_axis;
  per_axis.isotropic_scale = false;
  const ModelData iso = roam_host::learn_model(set, LearnOptions{});
  const ModelData aniso = roam_host::learn_model(set, per_axis);
  const Vec<2> start(15.0, 2.0);
  const auto a = roam::evaluate_learned(iso.view<2>(), start);
  const auto b = roam::evaluate_learned(aniso.view<2>(), start);
  CHECK((a.status & roam::kInfoOutsideRegions) == 0);
  CHECK((b.status & roam::kInfoOutsideRegions) != 0);
  check_rollouts<2>(iso, {start}, "thin, isotropic");
}

TEST_CASE("learner: same input and seed give a byte-identical model file") {
  const fs::path dir = scratch_directory("determinism");
  // From a CSV file, as `roam learn --csv` reads it.
  const DemonstrationSet b = branching_set();
  write_csv(b, dir / "branching.csv");
  const std::string csv_path = (dir / "branching.csv").string();
  const auto learn_and_write = [&](const DemonstrationSet& set, const LearnOptions& o, const std::string& name) {
    ModelData m = roam_host::learn_model(set, o);
    const fs::path file = dir / name;
    roam_host::write_model_file(m, file.string());
    return read_bytes(file);
  };
  const LearnOptions defaults;
  const std::string first = learn_and_write(roam_host::load_demonstration_csv(csv_path, 1), defaults, "a.json");
  const std::string second = learn_and_write(roam_host::load_demonstration_csv(csv_path, 1), defaults, "b.json");
  REQUIRE(first.size() > 1000);
  CHECK(first == second);

  // A LASA shape, against the shared model learned earlier in the process.
  ModelData shared = lasa("Multi_Models_1").model;
  roam_host::write_model_file(shared, (dir / "mm1.json").string());
  CHECK(learn_and_write(lasa("Multi_Models_1").train, defaults, "mm2.json") == read_bytes(dir / "mm1.json"));

  // The seed reaches the clustering: some other seed gives other centers (all of them valid).
  bool differs = false;
  for (std::uint64_t seed = 2; seed <= 6; ++seed) {
    LearnOptions o;
    o.seed = seed;
    o.clusters = 8;
    const ModelData m = roam_host::learn_model(b, o);
    CHECK(m.training.seed == seed);
    CHECK(roam::model_is_valid(m.view<2>()));
    LearnOptions o1 = o;
    o1.seed = 1;
    differs |= m.centers != roam_host::learn_model(b, o1).centers;
    if (differs) break;
  }
  CHECK(differs);
  fs::remove_all(dir);
}

TEST_CASE("learner: a fixed number of clusters K gives at most K clusters") {
  const DemonstrationSet set = branching_set();
  for (int k : {1, 2, 3, 5, 8, 12}) {
    LearnOptions o;
    o.clusters = k;
    const ModelData m = roam_host::learn_model(set, o);
    CAPTURE(k);
    CHECK(m.cluster_count >= 1);
    CHECK(m.cluster_count <= k);
    CHECK(m.training.clusters_option == std::to_string(k));
    CHECK(m.centers.size() == std::size_t(2 * m.cluster_count));
    CHECK(m.sv_begin.size() == std::size_t(2 * m.cluster_count + 1));
    check_tree(m);
    check_local_attractors<2>(m, "branching, K = " + std::to_string(k));
    check_rollouts<2>(m, demo_starts<2>(set), "branching, K = " + std::to_string(k));
  }
  CHECK(roam_host::learn_model(set, LearnOptions{}).training.clusters_option == "auto");
}

// ---- the hierarchy ---------------------------------------------------------------------------

TEST_CASE("learner: branching demonstrations make a tree whose branches both lead to the trunk") {
  const DemonstrationSet set = branching_set();
  for (const bool isotropic : {true, false}) {
  for (int k : {0, 6, 12}) {
    LearnOptions o;
    o.clusters = k;
    o.isotropic_scale = isotropic;
    const ModelData m = roam_host::learn_model(set, o);
    CAPTURE(isotropic);
    CAPTURE(k);
    CAPTURE(m.cluster_count);
    check_tree(m);
    const int root = root_of(m);
    REQUIRE(root >= 0);
    // The root holds the attractor.
    CHECK(nearest_center<2>(m, Eigen::Map<const Vec<2>>(m.attractor.data())) == root);

    // Every parent has a higher mean sequence value than its child.
    const std::vector<double> seq = mean_sequence<2>(m, set);
    for (int c = 0; c < m.cluster_count; ++c) {
      const int p = m.parent[std::size_t(c)];
      if (p < 0 || p == root) continue;
      CAPTURE(c);
      CHECK(seq[std::size_t(p)] > seq[std::size_t(c)]);
    }

    // Branch clusters (cells that only one branch's demonstrations visit: ≥ 95 % of their
    // samples) lead to the root without passing through the other branch's cells. Cells both
    // branches fill (the trunk, and near the merge) belong to neither.
    std::vector<int> from_a(std::size_t(m.cluster_count), 0), from_b(std::size_t(m.cluster_count), 0);
    for (std::size_t di = 0; di < set.demos.size(); ++di) {
      const auto& d = set.demos[di];
      for (std::size_t i = 0; i < d.size(); ++i) {
        const int c = nearest_center<2>(m, to_normalized<2>(m, Eigen::Map<const Vec<2>>(&d.position[2 * i])));
        ++(di < 3 ? from_a : from_b)[std::size_t(c)];
      }
    }
    int on_a = 0, on_b = 0;
    const auto branch_of = [&](int c) {
      const double a = from_a[std::size_t(c)], b = from_b[std::size_t(c)];
      return a >= 0.95 * (a + b) && a > 0 ? 1 : (b >= 0.95 * (a + b) && b > 0 ? -1 : 0);
    };
    for (int c = 0; c < m.cluster_count; ++c) {
      const int branch = branch_of(c);
      if (branch == 0) continue;
      (branch > 0 ? on_a : on_b) += 1;
      CAPTURE(c);
      CAPTURE(to_physical<2>(m, center<2>(m, c)).transpose());
      for (int q : chain_to_root(m, c)) {
        CAPTURE(q);
        CHECK(branch_of(q) != -branch);
      }
    }
    // The root is on the trunk.
    const Vec<2> r = to_physical<2>(m, center<2>(m, root));
    CHECK(r[0] < 15);
    CHECK(std::abs(r[1]) < 3);
    // Fixed K: some cells are one branch's, so the check above is not vacuous. (The automatic
    // choice with one scale for both axes settles on K = 3, whose cells all hold both branches.)
    if (k > 0 || !isotropic) {
      CHECK(on_a >= 1);
      CHECK(on_b >= 1);
    }
    check_local_attractors<2>(m, "branching");
    check_rollouts<2>(m, demo_starts<2>(set), "branching demo starts");
    check_rollouts<2>(m, random_starts<2>(m, 50, 99), "branching random starts");
  }
  }
}

TEST_CASE("learner: every LASA model's local attractors satisfy the convergence invariant") {
  std::ostringstream report;
  for (const char* name : kAllShapes) {
    const ModelData& m = lasa(name).model;
    CAPTURE(std::string(name));
    check_tree(m);
    const double slack = check_local_attractors<2>(m, name);
    report << name << " K=" << m.cluster_count << " slack=" << slack << "; ";
  }
  MESSAGE("local attractor slack (normalized): " << report.str());
}

// ---- evaluation of learned models ------------------------------------------------------------

TEST_CASE("learner: a model written and read back evaluates bit for bit like the learned one") {
  const fs::path dir = scratch_directory("roundtrip");
  for (const char* name : {"Multi_Models_2", "Snake"}) {
    const ModelData& m = lasa(name).model;
    const std::string file = (dir / (std::string(name) + ".json")).string();
    roam_host::write_model_file(m, file);
    const ModelData back = roam_host::read_model_file(file);
    CAPTURE(std::string(name));
    CHECK(back.cluster_count == m.cluster_count);
    CHECK(back.position_mean == m.position_mean);
    CHECK(back.position_scale == m.position_scale);
    CHECK(back.attractor == m.attractor);
    CHECK(back.centers == m.centers);
    CHECK(back.parent == m.parent);
    CHECK(back.local_attractor == m.local_attractor);
    CHECK(back.sv_begin == m.sv_begin);
    CHECK(back.support_vectors == m.support_vectors);
    CHECK(back.sv_coefficients == m.sv_coefficients);
    CHECK(back.svr_bias == m.svr_bias);
    CHECK(back.svr_gamma == m.svr_gamma);
    CHECK(back.region_radius == m.region_radius);
    CHECK(back.max_deviation == m.max_deviation);
    CHECK(back.training.data_hash == m.training.data_hash);
    CHECK(back.training.training_time_s == 0.0);  // the host's timing is not part of the model
    const auto a = m.view<2>();
    const auto b = back.view<2>();
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    int same = 0;
    for (int i = 0; i < 1000; ++i) {
      const Vec<2> x = to_physical<2>(m, Vec<2>(u(rng), u(rng)));
      const auto ra = roam::evaluate_learned(a, x);
      const auto rb = roam::evaluate_learned(b, x);
      same += ra.velocity[0] == rb.velocity[0] && ra.velocity[1] == rb.velocity[1] &&
              ra.convergence == rb.convergence && ra.cluster == rb.cluster && ra.status == rb.status;
    }
    CHECK(same == 1000);
    // And the round trip is a fixed point of the writer.
    const std::string again = (dir / "again.json").string();
    roam_host::write_model_file(back, again);
    CHECK(read_bytes(again) == read_bytes(file));
  }
  fs::remove_all(dir);
}

TEST_CASE("learner: learned LASA fields are finite everywhere and point within π/2 of their cell's ĉ") {
  for (const char* name : {"Angle", "Sine", "Snake", "heee", "Multi_Models_1", "Multi_Models_2"}) {
    const LearnedShape& s = lasa(name);
    const auto view = s.model.view<2>();
    CAPTURE(std::string(name));
    Vec<2> lo = Vec<2>::Constant(1e300), hi = -lo;
    for (const auto& d : s.all().demos) {
      for (std::size_t i = 0; i < d.size(); ++i) {
        lo = lo.cwiseMin(Eigen::Map<const Vec<2>>(&d.position[2 * i]));
        hi = hi.cwiseMax(Eigen::Map<const Vec<2>>(&d.position[2 * i]));
      }
    }
    const Vec<2> mid = 0.5 * (lo + hi), half = 1.5 * (hi - lo);  // 3× the bounding box
    int bad = 0, inside = 0, backwards = 0;
    double worst_angle = 0;
    Vec<2> worst_at = Vec<2>::Zero();
    const auto visit = [&](const Vec<2>& x) {
      const auto r = roam::evaluate_learned(view, x);
      if (!r.ok() || !roam::math::all_finite(r.velocity) || !roam::math::all_finite(r.convergence) ||
          r.cluster < 0) {
        ++bad;
        return;
      }
      if (!(r.velocity.norm() > 0)) return;
      // Outside the regions too: the distance to the cell's local attractor decreases there.
      if ((r.status & roam::kInfoOutsideRegions) == 0) ++inside;
      // Measured in normalized coordinates, where the convergence argument is made.
      const Vec<2> v = r.velocity.cwiseQuotient(Eigen::Map<const Vec<2>>(s.model.position_scale.data()));
      // ĉ of the cell: toward its local attractor (the distance to it is what decreases).
      const Vec<2> c = local_attractor<2>(s.model, r.cluster) - to_normalized<2>(s.model, x);
      if (!(c.norm() > 0)) return;
      const double angle = roam::angle_between<double, 2>(c.normalized(), v.normalized());
      if (angle > worst_angle) {
        worst_angle = angle;
        worst_at = x;
      }
      if (!(angle < kPi / 2)) ++backwards;
    };
    for (int i = 0; i < 200; ++i) {
      for (int j = 0; j < 200; ++j) {
        visit(Vec<2>(mid[0] + half[0] * (2.0 * i / 199 - 1), mid[1] + half[1] * (2.0 * j / 199 - 1)));
      }
    }
    for (double r : {1e3, 1e6, 1e9}) {
      for (int i = 0; i < 16; ++i) visit(Vec<2>(r * std::cos(kPi * i / 8), r * std::sin(kPi * i / 8)));
    }
    for (const auto& d : s.all().demos) {
      for (std::size_t i = 0; i < d.size(); ++i) visit(Eigen::Map<const Vec<2>>(&d.position[2 * i]));
    }
    for (int k = 0; k < s.model.cluster_count; ++k) {
      visit(to_physical<2>(s.model, center<2>(s.model, k)));
      visit(to_physical<2>(s.model, local_attractor<2>(s.model, k)));
    }
    CAPTURE(worst_angle);
    CAPTURE(worst_at.transpose());
    CHECK(bad == 0);
    CHECK(inside > 2000);
    CHECK(backwards == 0);
    CHECK(roam::evaluate_learned(view, physical_attractor<2>(s.model)).velocity == Vec<2>::Zero());
  }
}

// The protocol for jumps: dense horizontal lines over 1.5× the data's box, each
// interval whose direction changes by more than 0.02 rad bisected 45 times toward its larger
// half (to ~1e-13 of the box). A change that survives is a jump; it may lie only on a wall
// between cells that are not parent and child whose wall direction is gated shut or partly
// (the two cells' reference directions lead opposite ways along it, or nearly) — a separatrix,
// which the field leaves on both sides — never on a wall whose gate is open, a transparent
// face, the region's edge or outside. Speed likewise.
struct JumpSurvey {
  int lines = 0, candidates = 0, wall_jumps = 0, walls_not_separating = 0, walls_open = 0,
      walls_shut = 0, other_jumps = 0, speed_jumps = 0;
  double worst_other = 0;
  Vec<2> other_at = Vec<2>::Zero();
};

JumpSurvey survey_jumps(const ModelData& m, const DemonstrationSet& demos, int lines, int samples) {
  const auto view = m.view<2>();
  Vec<2> lo = Vec<2>::Constant(1e300), hi = -lo;
  for (const auto& d : demos.demos) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      lo = lo.cwiseMin(Eigen::Map<const Vec<2>>(&d.position[2 * i]));
      hi = hi.cwiseMax(Eigen::Map<const Vec<2>>(&d.position[2 * i]));
    }
  }
  const Vec<2> mid = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
  const auto direction = [&](const Vec<2>& x, double* speed) {
    const auto r = roam::evaluate_learned(view, x);
    *speed = r.velocity.norm();
    // In normalized coordinates, where the cells are.
    const Vec<2> v = r.velocity.cwiseQuotient(Eigen::Map<const Vec<2>>(m.position_scale.data()));
    return Vec<2>(v.norm() > 0 ? Vec<2>(v.normalized()) : Vec<2>::Zero());
  };
  const auto angle = [](const Vec<2>& a, const Vec<2>& b) {
    return std::atan2(std::abs(a[0] * b[1] - a[1] * b[0]), a.dot(b));
  };
  JumpSurvey out;
  const double width = 2 * half[0];
  for (int li = 0; li < lines; ++li) {
    const double y = mid[1] + half[1] * (2.0 * (li + 0.5) / lines - 1);
    ++out.lines;
    double sa = 0, sb = 0;
    Vec<2> xa(mid[0] - half[0], y);
    Vec<2> da = direction(xa, &sa);
    for (int i = 1; i <= samples; ++i) {
      const Vec<2> xb(mid[0] - half[0] + width * i / samples, y);
      const Vec<2> db = direction(xb, &sb);
      const bool speed_step = std::abs(sa - sb) > 0.02 * std::max(sa, sb);
      if (angle(da, db) > 0.02 || speed_step) {
        ++out.candidates;
        Vec<2> l = xa, r = xb, dl = da, dr = db;
        double sl = sa, sr = sb;
        for (int it = 0; it < 45; ++it) {
          const Vec<2> c = 0.5 * (l + r);
          double sc = 0;
          const Vec<2> dc = direction(c, &sc);
          const double left = angle(dl, dc) + std::abs(sl - sc) / std::max(sl, 1e-300);
          const double right = angle(dc, dr) + std::abs(sc - sr) / std::max(sr, 1e-300);
          if (left >= right) {
            r = c, dr = dc, sr = sc;
          } else {
            l = c, dl = dc, sl = sc;
          }
        }
        const double jump = angle(dl, dr);
        const double rel_speed = std::abs(sl - sr) / std::max({sl, sr, 1e-300});
        if (jump > 1e-3 || rel_speed > 1e-3) {
          // Which face: the two nearest centers at the jump.
          const int k1 = nearest_center<2>(m, to_normalized<2>(m, l));
          const int k2 = nearest_center<2>(m, to_normalized<2>(m, r));
          const bool tree_pair = k1 != k2 && (m.parent[std::size_t(k1)] == k2 || m.parent[std::size_t(k2)] == k1);
          if (jump > 1e-3 && k1 != k2 && !tree_pair) {
            ++out.wall_jumps;
            // A separatrix: each side moves away from the wall, into its own cell.
            const Vec<2> n = center<2>(m, k2) - center<2>(m, k1);
            if (!(dl.dot(n) < 0 && dr.dot(n) > 0)) ++out.walls_not_separating;
            // Only where the wall's direction is not taken in full.
            const Vec<2> xn = to_normalized<2>(m, 0.5 * (l + r));
            double gate = -1;
            roam::detail::wall_direction(view, k1, k2, roam::detail::reference_direction(view, k1, xn),
                                         roam::detail::reference_direction(view, k2, xn), &gate);
            if (gate >= 1) ++out.walls_open;
            if (gate <= 0) ++out.walls_shut;
          } else if (jump > 1e-3) {
            ++out.other_jumps;
            if (jump > out.worst_other) {
              out.worst_other = jump;
              out.other_at = 0.5 * (l + r);
            }
          }
          // The speed is blended over every face: it never jumps.
          if (rel_speed > 1e-3) ++out.speed_jumps;
        }
      }
      xa = xb, da = db, sa = sb;
    }
  }
  return out;
}

TEST_CASE("learner: learned LASA fields are continuous except on separatrix walls") {
  std::ostringstream report;
  for (const char* name : {"Angle", "Sine", "heee", "Leaf_1", "Multi_Models_1", "Multi_Models_3"}) {
    const LearnedShape& s = lasa(name);
    const JumpSurvey j = survey_jumps(s.model, s.all(), 40, 1500);
    CAPTURE(std::string(name));
    CAPTURE(j.worst_other);
    CAPTURE(j.other_at.transpose());
    CHECK(j.lines == 40);
    CHECK(j.other_jumps == 0);
    CHECK(j.speed_jumps == 0);
    CHECK(j.walls_not_separating == 0);
    CHECK(j.walls_open == 0);
    report << name << ": " << j.candidates << " steep intervals, " << j.wall_jumps << " jumps on walls ("
           << j.walls_shut << " gated shut); ";
  }
  MESSAGE("continuity survey (40 lines × 1500 samples, bisected): " << report.str());
}

TEST_CASE("learner: every rollout on LASA converges, from the demo starts and random starts") {
  std::ostringstream report;
  for (const char* name : {"Angle", "Sine", "Snake", "heee", "Multi_Models_1", "Multi_Models_2",
                           "Multi_Models_3", "Multi_Models_4"}) {
    const LearnedShape& s = lasa(name);
    RolloutStats stats;
    check_rollouts<2>(s.model, demo_starts<2>(s.all()), std::string(name) + " demo starts", 1.0, &stats);
    check_rollouts<2>(s.model, random_starts<2>(s.model, 50, 1234), std::string(name) + " random starts", 1.0,
                      &stats);
    report << name << " " << stats.worst_steps << " steps, " << stats.overshoots << " overshoots; ";
  }
  MESSAGE("LASA rollouts (most Euler steps to the attractor, Euler steps across a wall): " << report.str());
}

TEST_CASE("learner: 3D helices learn a model whose every rollout converges") {
  const DemonstrationSet set = helix_set();
  const ModelData m = roam_host::learn_model(set, LearnOptions{});
  CHECK(m.dimension == 3);
  CHECK(m.sv_begin.size() == std::size_t(3 * m.cluster_count + 1));
  REQUIRE(roam::model_is_valid(m.view<3>()));
  check_tree(m);
  check_local_attractors<3>(m, "helices");
  CHECK((physical_attractor<3>(m) - Vec<3>(5, -3, 2)).norm() < 1e-9);
  RolloutStats stats;
  check_rollouts<3>(m, demo_starts<3>(set), "helix demo starts", 1.0, &stats);
  check_rollouts<3>(m, random_starts<3>(m, 50, 77), "helix random starts", 1.0, &stats);
  MESSAGE("helices: K = " << m.cluster_count << ", most Euler steps " << stats.worst_steps
                          << ", Euler steps across a wall " << stats.overshoots);
  // Round trip in 3D too.
  const fs::path dir = scratch_directory("helix");
  roam_host::write_model_file(m, (dir / "helix.json").string());
  const ModelData back = roam_host::read_model_file((dir / "helix.json").string());
  CHECK(back.dimension == 3);
  const Vec<3> x(12, 4, 20);
  CHECK(roam::evaluate_learned(back.view<3>(), x).velocity == roam::evaluate_learned(m.view<3>(), x).velocity);
  fs::remove_all(dir);
}

// Real robot demonstrations: the four 3D KUKA sets of ds-opt (metres), learned from their
// odd-numbered demonstrations as roam learn-bench does. The tree, the local-attractor invariant,
// rollouts from every demonstration start (train and test) and random starts within 1 cm, a
// model file round trip and byte-identical output for the same input and seed, in 3D.
TEST_CASE("learner: the 3D KUKA sets (ds-opt) learn models whose every rollout reaches 1 cm") {
  const fs::path dir = scratch_directory("kuka");
  std::ostringstream report;
  for (const char* name : {"3D_sink", "3D_Cshape_top", "3D-cube-pick", "3D_viapoint_1"}) {
    CAPTURE(std::string(name));
    const std::string file = (ds_opt_dir() / (std::string(name) + ".mat")).string();
    const DemonstrationSet all = roam_host::load_ds_opt(file, {}, 2);
    DemonstrationSet train, test;
    train.dimension = test.dimension = 3;
    for (std::size_t i = 0; i < all.demos.size(); ++i) (i % 2 == 0 ? train : test).demos.push_back(all.demos[i]);
    roam_host::align_end_points(train);
    roam_host::align_end_points(test, train.demos.front().end_position);
    const ModelData m = roam_host::learn_model(train, LearnOptions{});
    REQUIRE(m.dimension == 3);
    REQUIRE(roam::model_is_valid(m.view<3>()));
    check_tree(m);
    check_local_attractors<3>(m, name);
    CHECK((physical_attractor<3>(m) - Vec<3>(Eigen::Map<const Vec<3>>(train.demos[0].end_position.data()))).norm() <
          1e-9);
    RolloutStats stats;
    check_rollouts<3>(m, demo_starts<3>(train), std::string(name) + " train starts", 0.01, &stats);
    check_rollouts<3>(m, demo_starts<3>(test), std::string(name) + " test starts", 0.01, &stats);
    check_rollouts<3>(m, random_starts<3>(m, 30, 99), std::string(name) + " random starts", 0.01, &stats);
    report << name << " K=" << m.cluster_count << " " << stats.worst_steps << " steps; ";

    const std::string a = (dir / "a.json").string(), b = (dir / "b.json").string();
    roam_host::write_model_file(m, a);
    const ModelData back = roam_host::read_model_file(a);
    CHECK(back.centers == m.centers);
    CHECK(back.support_vectors == m.support_vectors);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-2.0, 2.0);
    int same = 0;
    for (int i = 0; i < 200; ++i) {
      const Vec<3> x = to_physical<3>(m, Vec<3>(u(rng), u(rng), u(rng)));
      same += roam::evaluate_learned(back.view<3>(), x).velocity == roam::evaluate_learned(m.view<3>(), x).velocity;
    }
    CHECK(same == 200);
    roam_host::write_model_file(roam_host::learn_model(train, LearnOptions{}), b);
    CHECK(read_bytes(a) == read_bytes(b));  // same input and seed: same bytes
  }
  MESSAGE("KUKA sets: " << report.str());
  fs::remove_all(dir);
}

// The bound is what is asserted, and the name says it. Measured in the release build on a
// loaded 2-core machine: 0.003–0.11 s a shape, 1.1 s for all 30; the sanitize tier runs this
// too, several times slower, hence the margin.
TEST_CASE("learner: training any one LASA shape takes under 5 seconds") {
  std::ostringstream report;
  double total = 0, slowest = 0;
  for (const char* name : kAllShapes) {
    const double t = lasa(name).model.training.training_time_s;
    CAPTURE(std::string(name));
    CHECK(t > 0);
    CHECK(t < 5.0);
    total += t;
    slowest = std::max(slowest, t);
    report << name << " " << t << "; ";
  }
  MESSAGE("training time per shape (s): " << report.str() << " total " << total << ", slowest " << slowest);
}

// ---- regressors' hyperparameters (docs/algorithm.md §6.6) -----------------------------------------

// Held-out figures on the training demonstrations alone: learn on three of LASA demos 1–4,
// measure on the fourth, for each of the four (never on 5–7, the benchmark's test demos).
// Summed over a few shapes and the folds: the mean absolute velocity error (the benchmarks'
// RMSE, per-point RMS over dimensions) and ė (1 − cos of the angle) at the held-out samples.
struct HeldOut {
  double velocity_error = 0, edot = 0;
};

HeldOut held_out(const LearnOptions& o) {
  HeldOut h;
  for (const char* name : {"Angle", "GShape", "Khamesh", "Sine", "Snake", "Trapezoid"}) {
    const std::string path = (lasa_dir() / (std::string(name) + ".mat")).string();
    for (int out = 1; out <= 4; ++out) {
      std::vector<int> train;
      for (int d = 1; d <= 4; ++d) {
        if (d != out) train.push_back(d);
      }
      const ModelData m = roam_host::learn_model(roam_host::load_lasa(path, train, 2), o);
      const DemonstrationSet held = roam_host::load_lasa(path, {out}, 2);
      const auto view = m.view<2>();
      double error = 0, edot = 0;
      const Demonstration& d = held.demos.at(0);
      for (std::size_t i = 0; i < d.size(); ++i) {
        const Vec<2> x(d.position[2 * i], d.position[2 * i + 1]), v(d.velocity[2 * i], d.velocity[2 * i + 1]);
        const Vec<2> f = roam::evaluate_learned(view, x).velocity;
        error += (f - v).norm() / std::sqrt(2.0);
        if (f.norm() > 0 && v.norm() > 0) edot += 1 - f.dot(v) / (f.norm() * v.norm());
      }
      h.velocity_error += error / double(d.size());
      h.edot += edot / double(d.size());
    }
  }
  return h;
}

TEST_CASE("learner: the speed's length scale and C are chosen per cluster from the grids") {
  // The RBF γ of a regressor is 1/(2 (f·l)²), l the cluster's spread: the deviation keeps f = 1
  // (its grids are empty), the speed's f comes from {1, 2, 4}, so their γ ratio is f².
  int widened = 0, clusters = 0;
  for (const char* name : {"Angle", "Sine", "Snake", "Multi_Models_1"}) {
    const ModelData& m = lasa(name).model;
    for (int c = 0; c < m.cluster_count; ++c) {
      const double ratio = m.svr_gamma[std::size_t(2 * c)] / m.svr_gamma[std::size_t(2 * c + 1)];
      CAPTURE(std::string(name));
      CAPTURE(c);
      CAPTURE(ratio);
      bool on_grid = false;
      for (double f : {1.0, 2.0, 4.0}) on_grid |= std::abs(ratio - f * f) < 1e-9 * f * f;
      CHECK(on_grid);
      widened += ratio > 1.5 ? 1 : 0;
      ++clusters;
    }
  }
  MESSAGE(widened << " of " << clusters << " speed regressors got a wider length scale");
  CHECK(widened > 0);
  CHECK(widened < clusters);

  // Without cross-validation both use the fixed length scale.
  LearnOptions fixed;
  fixed.cross_validate = false;
  const ModelData m = roam_host::learn_model(lasa("Angle").train, fixed);
  for (int c = 0; c < m.cluster_count; ++c) {
    CHECK(m.svr_gamma[std::size_t(2 * c)] == doctest::Approx(m.svr_gamma[std::size_t(2 * c + 1)]).epsilon(1e-12));
  }
}

TEST_CASE("learner: virtual samples beside the motion lower the held-out errors") {
  LearnOptions none;
  none.lateral_offset_2d = 0;
  const HeldOut with = held_out(LearnOptions{}), without = held_out(none);
  MESSAGE("held-out edot (sum over 6 shapes, 4 folds): " << with.edot << " with virtual samples, " << without.edot
                                               << " without; velocity error " << with.velocity_error << " and "
                                               << without.velocity_error);
  CHECK(with.edot < 0.9 * without.edot);
  CHECK(with.velocity_error < without.velocity_error);
  // They count against the point budget: no regressor has more support vectors than it.
  const ModelData& m = lasa("Angle").model;
  for (std::size_t r = 0; r + 1 < m.sv_begin.size(); ++r) {
    CHECK(m.sv_begin[r + 1] - m.sv_begin[r] <= std::uint32_t(LearnOptions{}.max_training_points));
  }
}

// ---- errors ------------------------------------------------------------------------------------

TEST_CASE("learner: demonstrations that do not move are an InputError naming the source") {
  DemonstrationSet still;
  still.source = "still.csv";
  for (int i = 0; i < 2; ++i) still.demos.push_back(make_demo<2>([](double) { return Vec<2>(3, 4); }, 50, 1.0));
  CHECK(contains(error_of([&] { (void)roam_host::learn_model(still, LearnOptions{}); }), "still.csv: "));
  CHECK(contains(error_of([&] { (void)roam_host::learn_model(still, LearnOptions{}); }), "do not move"));

  // Positions that differ, but every recorded velocity zero: nothing to learn a direction from.
  DemonstrationSet zero = branching_set();
  zero.source = "zero-velocity.csv";
  for (auto& d : zero.demos) std::fill(d.velocity.begin(), d.velocity.end(), 0.0);
  CHECK(contains(error_of([&] { (void)roam_host::learn_model(zero, LearnOptions{}); }), "zero-velocity.csv: "));

  DemonstrationSet empty;
  empty.source = "empty.csv";
  CHECK(contains(error_of([&] { (void)roam_host::learn_model(empty, LearnOptions{}); }), "empty.csv: "));

  DemonstrationSet tiny;
  tiny.source = "tiny.csv";
  tiny.demos.push_back(make_demo<2>([](double s) { return Vec<2>(s, 0); }, 2, 1.0));
  CHECK(contains(error_of([&] { (void)roam_host::learn_model(tiny, LearnOptions{}); }), "tiny.csv: "));

  DemonstrationSet four_d;
  four_d.dimension = 4;
  four_d.source = "4d.csv";
  CHECK(contains(error_of([&] { (void)roam_host::learn_model(four_d, LearnOptions{}); }), "4d.csv: "));
}
