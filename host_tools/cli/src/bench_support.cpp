// The benchmarks' shared measurements (bench_support.hpp).
#include "bench_support.hpp"

#include <roam/learned_model.hpp>

#include <algorithm>
#include <cstdio>
#include <random>
#include <sstream>

#include "roam_schema/atomic_file.hpp"

namespace roam_cli {
namespace {

namespace metrics = roam_host::metrics;

template <int D>
using Vec = roam::Vector<double, D>;

template <int D>
bool converges_d(const roam_host::ModelData& model, const std::vector<double>& start,
                 double radius) {
  const auto view = model.view<D>();
  const std::vector<double> a = model.physical_attractor();
  const Vec<D> attractor = Eigen::Map<const Vec<D>>(a.data());
  Vec<D> x = Eigen::Map<const Vec<D>>(start.data());
  for (int step = 0; step < 3000; ++step) {
    if ((x - attractor).norm() <= radius) return true;
    const auto s = roam::evaluate_learned(view, x);
    if (!s.ok()) return false;
    x += 0.01 * s.velocity;
  }
  return (x - attractor).norm() <= radius;
}

template <int D>
metrics::VectorField field_d(const roam_host::ModelData& model) {
  return [view = model.view<D>()](const double* x, double* v) {
    const auto s = roam::evaluate_learned(view, Vec<D>(Eigen::Map<const Vec<D>>(x)));
    for (int d = 0; d < D; ++d) v[d] = s.velocity[d];
  };
}

metrics::Trajectory stack(const roam_host::DemonstrationSet& set, bool velocity) {
  metrics::Trajectory t;
  t.dim = set.dimension;
  for (const auto& d : set.demos) {
    const auto& v = velocity ? d.velocity : d.position;
    t.x.insert(t.x.end(), v.begin(), v.end());
  }
  return t;
}

}  // namespace

metrics::VectorField learned_field(const roam_host::ModelData& model) {
  return model.dimension == 2 ? field_d<2>(model) : field_d<3>(model);
}

SplitAccuracy split_accuracy(const metrics::VectorField& field,
                             const roam_host::DemonstrationSet& split, double stop_speed) {
  SplitAccuracy a;
  const metrics::Trajectory x = stack(split, false), v = stack(split, true);
  a.rmse = metrics::velocity_rmse(field, x, v);
  a.edot = metrics::edot(field, x, v);
  std::vector<metrics::Trajectory> demos;
  for (const auto& d : split.demos) demos.push_back(metrics::Trajectory{split.dimension, d.position});
  const auto results = metrics::dtwd_split(field, demos, 19, 0.01, 3000, stop_speed);
  for (const auto& r : results) a.dtwd += r.value;
  a.dtwd /= double(results.size());
  return a;
}

metrics::DirectionBound direction_bound(const roam_host::DemonstrationSet& train,
                                        const roam_host::DemonstrationSet& test) {
  return metrics::nearest_direction_bound(stack(train, false), stack(train, true), stack(test, false),
                                          stack(test, true));
}

bool converges(const roam_host::ModelData& model, const std::vector<double>& start, double radius) {
  return model.dimension == 2 ? converges_d<2>(model, start, radius)
                              : converges_d<3>(model, start, radius);
}

std::vector<std::vector<double>> random_starts(const roam_host::ModelData& model,
                                               std::uint64_t seed, int count) {
  const auto dim = static_cast<std::size_t>(model.dimension);
  const auto center = [&](int k, std::size_t d) { return model.centers[std::size_t(k) * dim + d]; };
  std::vector<double> lo(dim, 1e300), hi(dim, -1e300);
  for (int k = 0; k < model.cluster_count; ++k) {
    for (std::size_t d = 0; d < dim; ++d) {
      lo[d] = std::min(lo[d], center(k, d) - model.region_radius);
      hi[d] = std::max(hi[d], center(k, d) + model.region_radius);
    }
  }
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> starts;
  std::vector<double> xn(dim);
  for (int tries = 0; int(starts.size()) < count && tries < 1000 * count; ++tries) {
    for (std::size_t d = 0; d < dim; ++d) xn[d] = lo[d] + u(rng) * (hi[d] - lo[d]);
    bool inside = false;
    for (int k = 0; k < model.cluster_count && !inside; ++k) {
      double sq = 0;
      for (std::size_t d = 0; d < dim; ++d) sq += (xn[d] - center(k, d)) * (xn[d] - center(k, d));
      inside = std::sqrt(sq) <= model.region_radius;
    }
    if (!inside) continue;
    std::vector<double> x(dim);
    for (std::size_t d = 0; d < dim; ++d) x[d] = model.position_mean[d] + model.position_scale[d] * xn[d];
    starts.push_back(x);
  }
  return starts;
}

int count_converged(const roam_host::ModelData& model,
                    const std::vector<std::vector<double>>& starts, double radius) {
  int reached = 0;
  for (const auto& s : starts) reached += converges(model, s, radius) ? 1 : 0;
  return reached;
}

std::vector<std::vector<double>> demo_starts(const roam_host::DemonstrationSet& set) {
  std::vector<std::vector<double>> starts;
  const auto dim = static_cast<std::size_t>(set.dimension);
  for (const auto& d : set.demos) starts.emplace_back(d.position.begin(), d.position.begin() + long(dim));
  return starts;
}

void write_report_csv(const std::string& path, const std::string& header,
                      const std::vector<ReportRow>& rows) {
  std::ostringstream csv;
  csv << header << "\n";
  for (const ReportRow& r : rows) {
    csv << r.name;
    for (double v : r.values) {
      char buf[40];
      std::snprintf(buf, sizeof buf, ",%.10g", v);
      csv << buf;
    }
    csv << "\n";
  }
  roam_host::write_text_file_atomically(path, csv.str());
}

}  // namespace roam_cli
