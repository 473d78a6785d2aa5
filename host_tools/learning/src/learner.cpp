// Learning a K-Means cluster model from demonstrations. See roam/learned_model.hpp for what the
// tables mean at evaluation time; this file decides their values.
//
// Steps: normalize (mean, one standard deviation for all axes); cluster the features [ξ̂, v̂, s] with k-means++
// (OpenCV, seeded); refine the centers in position space (at run time only the position is
// known); build the tree from the transitions the demonstrations make (parent = the most used
// successor with a higher mean sequence value); place each cluster's local attractor just
// across the face it shares with its parent, where the demonstrations cross; regress the
// deviation from the local reference direction and the speed with RBF SVRs (libsvm).
#include "roam_learning/learner.hpp"
#include "roam_learning/metrics.hpp"

#include "roam_schema/errors.hpp"

#include <opencv2/core.hpp>
#include <svm.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace roam_host {
namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
struct Sample {
  Vec<D> x;       // normalized position
  Vec<D> dir;     // unit direction of the velocity in normalized coordinates
  double speed;   // physical speed
  double seq;     // i / N within its demonstration
  int demo;
};

template <int D>
struct Prepared {
  Vec<D> mean, scale, attractor;  // attractor normalized
  std::vector<Sample<D>> samples;
  std::vector<std::vector<int>> by_demo;  // sample indices of each demonstration, in order
  double median_speed = 0, max_speed = 0;
};

template <int D>
Prepared<D> prepare(const DemonstrationSet& set, bool isotropic) {
  Prepared<D> p;
  std::size_t total = 0;
  for (const auto& d : set.demos) total += d.size();
  if (set.demos.empty() || total < 4) throw InputError(set.source + ": too few samples to learn from");
  Vec<D> sum = Vec<D>::Zero(), sq = Vec<D>::Zero(), end = Vec<D>::Zero();
  for (const auto& d : set.demos) {
    for (std::size_t i = 0; i < d.size(); ++i) {
      const Vec<D> x = Eigen::Map<const Vec<D>>(&d.position[i * D]);
      sum += x;
      sq += x.cwiseProduct(x);
    }
    end += d.end_position.size() == std::size_t(D) ? Vec<D>(Eigen::Map<const Vec<D>>(d.end_position.data()))
                                                   : Vec<D>(Eigen::Map<const Vec<D>>(&d.position[(d.size() - 1) * D]));
  }
  p.mean = sum / double(total);
  const Vec<D> var = (sq / double(total) - p.mean.cwiseProduct(p.mean)).cwiseMax(0.0);
  if (!(var.maxCoeff() > 0)) throw InputError(set.source + ": the demonstrations do not move");
  if (isotropic) {
    // One scale for every axis (the RMS standard deviation): the axes share a unit, and the
    // cells, distances and kernels then keep the workspace's geometry. Per-axis scaling
    // stretches an axis the demonstrations barely use, so a start slightly off along it lands
    // far outside the data in normalized space.
    p.scale = Vec<D>::Constant(std::sqrt(var.sum() / double(D)));
  } else {
    p.scale = var.cwiseSqrt();
    // A flat demonstration set (one axis constant) keeps a small, positive scale on that axis.
    p.scale = p.scale.cwiseMax(1e-3 * p.scale.maxCoeff());
  }
  p.attractor = (end / double(set.demos.size()) - p.mean).cwiseQuotient(p.scale);

  std::vector<double> speeds;
  for (std::size_t di = 0; di < set.demos.size(); ++di) {
    const auto& d = set.demos[di];
    std::vector<int> idx;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const Vec<D> v = Eigen::Map<const Vec<D>>(&d.velocity[i * D]);
      const double speed = v.norm();
      if (!(speed > 0)) continue;  // at rest: no direction to learn
      Sample<D> s;
      s.x = (Eigen::Map<const Vec<D>>(&d.position[i * D]) - p.mean).cwiseQuotient(p.scale);
      s.dir = v.cwiseQuotient(p.scale).normalized();
      s.speed = speed;
      s.seq = double(i) / double(d.size());
      s.demo = int(di);
      idx.push_back(int(p.samples.size()));
      p.samples.push_back(s);
      speeds.push_back(speed);
    }
    p.by_demo.push_back(idx);
  }
  if (p.samples.size() < 4) throw InputError(set.source + ": too few moving samples to learn from");
  std::sort(speeds.begin(), speeds.end());
  p.median_speed = speeds[speeds.size() / 2];
  p.max_speed = speeds.back();
  return p;
}

template <int D>
struct Clusters {
  std::vector<Vec<D>> centers;
  std::vector<int> label;  // nearest center of every sample
};

template <int D>
int nearest(const std::vector<Vec<D>>& centers, const Vec<D>& x) {
  int best = 0;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < centers.size(); ++k) {
    const double d = (x - centers[k]).squaredNorm();
    if (d < bd) {
      bd = d;
      best = int(k);
    }
  }
  return best;
}

// Assigns samples to the nearest center and moves centers to their means (Lloyd steps in
// position space), dropping clusters that end up with too few samples.
template <int D>
void refine_in_position_space(const Prepared<D>& p, Clusters<D>* c, int max_iterations) {
  const std::size_t n = p.samples.size();
  for (int it = 0; it <= max_iterations; ++it) {
    std::vector<int> label(n);
    for (std::size_t i = 0; i < n; ++i) label[i] = nearest(c->centers, p.samples[i].x);
    const std::size_t k = c->centers.size();
    std::vector<Vec<D>> sum(k, Vec<D>::Zero());
    std::vector<int> count(k, 0);
    for (std::size_t i = 0; i < n; ++i) {
      sum[label[i]] += p.samples[i].x;
      ++count[label[i]];
    }
    const int min_count = std::max(3, int(0.2 * double(n) / double(k)));
    std::vector<Vec<D>> next;
    for (std::size_t j = 0; j < k; ++j) {
      if (count[j] >= min_count) next.push_back(sum[j] / count[j]);
    }
    const bool stable = next.size() == k && label == c->label;
    c->label = label;
    if (next.empty()) break;
    c->centers = next;
    if (stable) break;
  }
  for (std::size_t i = 0; i < n; ++i) c->label[i] = nearest(c->centers, p.samples[i].x);
}

template <int D>
Clusters<D> kmeans(const Prepared<D>& p, int k, const LearnOptions& o) {
  const int n = int(p.samples.size());
  const int f = 2 * D + 1;
  cv::Mat features(n, f, CV_32F);
  for (int i = 0; i < n; ++i) {
    const auto& s = p.samples[i];
    for (int j = 0; j < D; ++j) {
      features.at<float>(i, j) = float(o.weight_position * s.x[j]);
      features.at<float>(i, D + j) = float(o.weight_direction * s.dir[j]);
    }
    features.at<float>(i, 2 * D) = float(o.weight_sequence * s.seq);
  }
  cv::Mat labels, centers;
  cv::theRNG().state = o.seed ? o.seed : 0x9e3779b97f4a7c15ull;  // 0 would make OpenCV's RNG degenerate
  cv::kmeans(features, std::min(k, n), labels,
             cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-6),
             o.kmeans_attempts, cv::KMEANS_PP_CENTERS, centers);
  // Position centers of the feature clusters.
  Clusters<D> c;
  std::vector<Vec<D>> sum(std::size_t(centers.rows), Vec<D>::Zero());
  std::vector<int> count(std::size_t(centers.rows), 0);
  for (int i = 0; i < n; ++i) {
    const int l = labels.at<int>(i);
    sum[l] += p.samples[i].x;
    ++count[l];
  }
  for (std::size_t j = 0; j < sum.size(); ++j) {
    if (count[j] > 0) c.centers.push_back(sum[j] / count[j]);
  }
  refine_in_position_space(p, &c, 10);
  for (int round = 0; round < o.sequence_split_rounds && split_out_of_sequence(p, &c, o); ++round) {
    refine_in_position_space(p, &c, 3);
  }
  return c;
}

// The partition must follow the demonstrations' progress, not only their position: the motion
// leaves a cell only once, through its parent face, and in the root it heads for the attractor
// within φ_max. So a cluster is split when
//  * a demonstration leaves it and comes back much later (its sequence value jumps by more than
//    o.sequence_gap between two visits): an inner turn of a spiral in an outer turn's cell;
//  * its visits (of any demonstrations; a visit that holds a demonstration's start always
//    counts) span more progress than that: a start near the attractor in the cell of another
//    demonstration's final approach, or in the root;
//  * it is the root and a good part of its samples head away from the attractor by more than
//    o.root_deviation_fraction·φ_max: the inner turns of a spiral, which the root would cut.
// Each visit becomes a center of its own (for the root: its samples before their
// demonstration's final approach, the suffix within that angle, by visit; the final approaches
// of all demonstrations stay one cluster); visits close in progress and position are merged
// again. Returns whether anything was split. Switched on by the data: on LASA it changes 6 of
// the 26 single shapes' models (README, "Motions away from the attractor and spirals").
template <int D>
bool split_out_of_sequence(const Prepared<D>& p, Clusters<D>* c, const LearnOptions& o) {
  const int k = int(c->centers.size());
  const int root = nearest(c->centers, p.attractor);
  struct Visit {
    Vec<D> sum = Vec<D>::Zero();
    double seq = 0;
    int count = 0;
    bool final = false;  // the root's final approach
    bool start = false;  // holds a demonstration's first sample: where a rollout starts
  };
  std::vector<std::vector<Visit>> visits(static_cast<std::size_t>(k));  // per cluster, all demos
  std::vector<bool> broken(std::size_t(k), false);
  visits[std::size_t(root)].emplace_back();
  visits[std::size_t(root)][0].final = true;
  const double root_limit = o.root_deviation_fraction * o.max_deviation;
  for (const auto& idx : p.by_demo) {
    // The final approach: the longest suffix heading for the attractor within root_limit
    // (samples at the attractor itself, whose direction is noise, do not end it).
    std::size_t final_from = idx.size();
    while (final_from > 0) {
      const auto& s = p.samples[std::size_t(idx[final_from - 1])];
      const Vec<D> to = p.attractor - s.x;
      if (to.norm() > 0.1 && std::acos(std::clamp(s.dir.dot(to.normalized()), -1.0, 1.0)) > root_limit) break;
      --final_from;
    }
    std::vector<int> open(std::size_t(k), -1);  // the visit of this demo in each cluster
    std::vector<double> last(std::size_t(k), -1.0);
    for (std::size_t q = 0; q < idx.size(); ++q) {
      const auto& s = p.samples[std::size_t(idx[q])];
      const auto l = std::size_t(c->label[std::size_t(idx[q])]);
      Visit* v = nullptr;
      if (int(l) == root && q >= final_from) {
        v = &visits[l][0];
      } else {
        if (open[l] < 0 || s.seq - last[l] > o.sequence_gap) {
          if (open[l] >= 0) broken[l] = true;
          open[l] = int(visits[l].size());
          visits[l].emplace_back();
        }
        v = &visits[l][std::size_t(open[l])];
        last[l] = s.seq;
      }
      v->sum += s.x;
      v->seq += s.seq;
      ++v->count;
      v->start |= q == 0;
    }
  }
  // The root breaks when a good part of its moving samples (o.root_outside_fraction) head away
  // from the attractor by more than root_limit, more than its dynamics turn well: a few such
  // samples of a curved approach are the regressor's to fit.
  {
    int beyond = 0, all = 0;
    for (std::size_t i = 0; i < p.samples.size(); ++i) {
      if (c->label[i] != root) continue;
      // A sample at rest has the sensor's noise for a direction (a robot's recording holds
      // many near its end): it says nothing about inner turns.
      if (p.samples[i].speed < o.root_min_speed_fraction * p.median_speed) continue;
      ++all;
      const Vec<D> to = p.attractor - p.samples[i].x;
      if (to.norm() > 0.1 && std::acos(std::clamp(p.samples[i].dir.dot(to.normalized()), -1.0, 1.0)) > root_limit) {
        ++beyond;
      }
    }
    if (beyond > 0 && double(beyond) >= o.root_outside_fraction * double(all)) {
      broken[std::size_t(root)] = true;
    }
  }
  // Visits of different demonstrations far apart in progress break a cluster too (the start of
  // one demonstration in the cell of another's final approach).
  for (int j = 0; j < k; ++j) {
    double lo = 2, hi = -1;
    for (const Visit& v : visits[std::size_t(j)]) {
      if (v.count < 3 && !v.start) continue;
      lo = std::min(lo, v.seq / v.count);
      hi = std::max(hi, v.seq / v.count);
    }
    if (hi - lo > o.sequence_gap) broken[std::size_t(j)] = true;
  }
  bool split = false;
  std::vector<Vec<D>> next;
  for (int j = 0; j < k; ++j) {
    if (!broken[std::size_t(j)] || int(c->centers.size()) - 1 + int(visits[std::size_t(j)].size()) > o.max_split_clusters) {
      next.push_back(c->centers[std::size_t(j)]);
      continue;
    }
    // The cluster's spread sets what counts as "close" for merging visits again.
    double spread = 0;
    int own = 0;
    for (std::size_t i = 0; i < p.samples.size(); ++i) {
      if (c->label[i] != j) continue;
      spread += (p.samples[i].x - c->centers[std::size_t(j)]).squaredNorm();
      ++own;
    }
    spread = std::sqrt(spread / std::max(own, 1));
    std::vector<Visit> groups;
    for (const Visit& v : visits[std::size_t(j)]) {
      if (v.count == 0) continue;
      bool merged = false;
      for (Visit& g : groups) {
        if (g.final == v.final && std::abs(g.seq / g.count - v.seq / v.count) < o.sequence_gap &&
            (g.sum / g.count - v.sum / v.count).norm() < 0.5 * spread) {
          g.sum += v.sum;
          g.seq += v.seq;
          g.count += v.count;
          g.start |= v.start;
          merged = true;
          break;
        }
      }
      if (!merged) groups.push_back(v);
    }
    int big = 0;  // a visit of one or two samples is noise at a face, unless a demonstration starts there
    for (const Visit& g : groups) big += g.count >= 3 || g.start ? 1 : 0;
    if (big < 2) {
      next.push_back(c->centers[std::size_t(j)]);
      continue;
    }
    split = true;
    for (const Visit& g : groups) {
      if (g.count >= 3 || g.start) next.push_back(g.sum / g.count);
    }
  }
  if (!split) return false;
  c->centers = next;
  return true;
}

template <int D>
struct Tree {
  std::vector<int> parent;
  std::vector<Vec<D>> local_attractor;
  int root = 0;
};

// Signed distance of y to the mid-plane between centers a and b, positive on b's side.
template <int D>
double plane_distance(const Vec<D>& a, const Vec<D>& b, const Vec<D>& y) {
  const Vec<D> n = (b - a).normalized();
  return (y - 0.5 * (a + b)).dot(n);
}

// A local attractor for k with parent p: on p's side of their mid-plane, strictly inside every
// other half-space of k's cell. Candidates: where the demonstrations cross, their mean, the
// centers' midpoint. Returns false when no candidate fits (the cells are not neighbours).
template <int D>
bool local_attractor_for(const std::vector<Vec<D>>& centers, int k, int p,
                         const std::vector<Vec<D>>& crossings, Vec<D>* out) {
  const Vec<D>& ck = centers[k];
  const Vec<D>& cp = centers[p];
  const double half = 0.5 * (cp - ck).norm();
  const Vec<D> n = (cp - ck).normalized();
  const Vec<D> mid = 0.5 * (ck + cp);
  std::vector<Vec<D>> candidates = crossings;
  if (!crossings.empty()) {
    Vec<D> mean = Vec<D>::Zero();
    for (const auto& q : crossings) mean += q;
    candidates.push_back(mean / double(crossings.size()));
  }
  candidates.push_back(mid);
  bool found = false;
  double best_slack = -std::numeric_limits<double>::infinity();
  for (const Vec<D>& q : candidates) {
    const Vec<D> a = q - (q - mid).dot(n) * n + 0.1 * half * n;  // just across the face
    double slack = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < centers.size(); ++j) {
      if (int(j) == k || int(j) == p) continue;
      const double margin = 0.05 * (centers[j] - ck).norm();
      slack = std::min(slack, -plane_distance<D>(ck, centers[j], a) - margin);
    }
    if (slack > 0 && slack > best_slack) {
      best_slack = slack;
      *out = a;
      found = true;
    }
  }
  return found;
}

// Builds the tree; returns the index of a cluster that has no valid parent (to be dropped), or
// −1 on success.
template <int D>
int build_tree(const Prepared<D>& p, const Clusters<D>& c, Tree<D>* t) {
  const int k = int(c.centers.size());
  std::vector<double> seq(k, 0.0);
  std::vector<int> count(k, 0);
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    seq[c.label[i]] += p.samples[i].seq;
    ++count[c.label[i]];
  }
  for (int j = 0; j < k; ++j) seq[j] = count[j] ? seq[j] / count[j] : 0.0;
  t->root = nearest(c.centers, p.attractor);
  seq[t->root] = std::numeric_limits<double>::infinity();

  // Transitions the demonstrations make, and where they cross.
  std::vector<std::vector<int>> moves(k, std::vector<int>(k, 0));
  std::map<std::pair<int, int>, std::vector<Vec<D>>> crossings;
  for (const auto& idx : p.by_demo) {
    for (std::size_t i = 1; i < idx.size(); ++i) {
      const int a = c.label[idx[i - 1]], b = c.label[idx[i]];
      if (a == b) continue;
      ++moves[a][b];
      auto& list = crossings[{a, b}];
      if (list.size() < 16) list.push_back(0.5 * (p.samples[idx[i - 1]].x + p.samples[idx[i]].x));
    }
  }
  // How many cells the demonstrations still cross from each cell to the root (breadth-first
  // over their transitions, backwards from the root; k + 1 when they never lead there). The
  // tree's order is (fewer crossings left, then higher mean sequence value): strict, so no cycle.
  // The mean sequence value alone misorders cells that hold several demonstrations at different
  // progress (the interleaved turns of spirals); the crossings follow each demonstration.
  std::vector<int> hops(std::size_t(k), k + 1);
  hops[std::size_t(t->root)] = 0;
  for (std::vector<int> frontier{t->root}; !frontier.empty();) {
    std::vector<int> next;
    for (int q : frontier) {
      for (int j = 0; j < k; ++j) {
        if (moves[std::size_t(j)][std::size_t(q)] > 0 && hops[std::size_t(j)] > hops[std::size_t(q)] + 1) {
          hops[std::size_t(j)] = hops[std::size_t(q)] + 1;
          next.push_back(j);
        }
      }
    }
    frontier = next;
  }
  const auto later = [&](int q, int j) {
    if (hops[std::size_t(q)] != hops[std::size_t(j)]) return hops[std::size_t(q)] < hops[std::size_t(j)];
    return seq[std::size_t(q)] > seq[std::size_t(j)];
  };
  t->parent.assign(k, -1);
  t->local_attractor.assign(k, p.attractor);
  for (int j = 0; j < k; ++j) {
    if (j == t->root) continue;
    std::vector<int> candidates;
    for (int q = 0; q < k; ++q) {
      if (q != j && later(q, j)) candidates.push_back(q);
    }
    std::sort(candidates.begin(), candidates.end(), [&](int a, int b) {
      if (moves[j][a] != moves[j][b]) return moves[j][a] > moves[j][b];
      return (c.centers[a] - c.centers[j]).squaredNorm() < (c.centers[b] - c.centers[j]).squaredNorm();
    });
    bool placed = false;
    for (int q : candidates) {
      Vec<D> a;
      const auto it = crossings.find({j, q});
      const std::vector<Vec<D>> none;
      if (local_attractor_for<D>(c.centers, j, q, it == crossings.end() ? none : it->second, &a)) {
        t->parent[j] = q;
        t->local_attractor[j] = a;
        placed = true;
        break;
      }
    }
    if (!placed) return j;
  }
  return -1;
}

// Deviation of a unit direction from the reference direction ĉ: the signed angle (2D) or the
// tangent coordinates in roam::orthogonal_basis(ĉ) (3D), as the core evaluates them.
template <int D>
Eigen::Matrix<double, D - 1, 1> deviation(const Vec<D>& c_hat, const Vec<D>& dir) {
  Eigen::Matrix<double, D - 1, 1> out;
  if constexpr (D == 2) {
    out[0] = roam::signed_angle<double>(c_hat, dir);
  } else {
    const Vec<D> t = roam::log_map<double, D>(c_hat, dir);
    const auto basis = roam::orthogonal_basis<double, D>(c_hat);
    for (int o = 0; o < D - 1; ++o) out[o] = t.dot(basis.col(o + 1));
  }
  return out;
}

template <int D>
struct Fit {
  Clusters<D> clusters;
  Tree<D> tree;
  double clipped = 1.0;  // fraction of own-cluster samples beyond φ_max
};

template <int D>
Fit<D> fit_structure(const Prepared<D>& p, int k, const LearnOptions& o) {
  Fit<D> fit;
  fit.clusters = kmeans(p, k, o);
  for (;;) {
    const int bad = build_tree(p, fit.clusters, &fit.tree);
    if (bad < 0) break;
    fit.clusters.centers.erase(fit.clusters.centers.begin() + bad);
    refine_in_position_space(p, &fit.clusters, 0);
  }
  int clipped = 0;
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    const int l = fit.clusters.label[i];
    const Vec<D> to = fit.tree.local_attractor[l] - p.samples[i].x;
    if (to.norm() == 0) continue;
    if (deviation<D>(to.normalized(), p.samples[i].dir).norm() > o.max_deviation) ++clipped;
  }
  fit.clipped = double(clipped) / double(p.samples.size());
  return fit;
}

// ---- libsvm ---------------------------------------------------------------------------------

void silent(const char*) {}

struct Regressor {
  double gamma = 1, bias = 0;
  std::vector<double> sv;    // [n][D]
  std::vector<double> coef;  // [n]
};

template <int D>
Regressor train_svr(const std::vector<Vec<D>>& x, const std::vector<double>& y, double gamma,
                    double epsilon, double c, double target_scale) {
  Regressor r;
  r.gamma = gamma;
  if (x.empty()) return r;
  std::vector<svm_node> nodes(x.size() * (D + 1));
  std::vector<svm_node*> rows(x.size());
  std::vector<double> targets(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int j = 0; j < D; ++j) nodes[i * (D + 1) + j] = svm_node{j + 1, x[i][j]};
    nodes[i * (D + 1) + D] = svm_node{-1, 0.0};
    rows[i] = &nodes[i * (D + 1)];
    targets[i] = y[i] / target_scale;
  }
  svm_problem prob;
  prob.l = int(x.size());
  prob.y = targets.data();
  prob.x = rows.data();
  svm_parameter param{};
  param.svm_type = EPSILON_SVR;
  param.kernel_type = RBF;
  param.gamma = gamma;
  param.C = c;
  param.p = epsilon;
  param.eps = 1e-3;
  param.cache_size = 64;
  param.shrinking = 1;
  param.probability = 0;
  if (const char* err = svm_check_parameter(&prob, &param)) {
    throw std::logic_error(std::string("libsvm: ") + err);
  }
  svm_set_print_string_function(&silent);
  std::unique_ptr<svm_model, void (*)(svm_model*)> model(svm_train(&prob, &param), [](svm_model* m) {
    svm_free_and_destroy_model(&m);
  });
  r.bias = -model->rho[0] * target_scale;
  for (int i = 0; i < model->l; ++i) {
    Vec<D> s = Vec<D>::Zero();
    for (const svm_node* node = model->SV[i]; node->index != -1; ++node) s[node->index - 1] = node->value;
    for (int j = 0; j < D; ++j) r.sv.push_back(s[j]);
    r.coef.push_back(model->sv_coef[0][i] * target_scale);
  }
  return r;
}

template <int D>
double predict(const Regressor& r, const Vec<D>& x) {
  double sum = r.bias;
  for (std::size_t i = 0; i < r.coef.size(); ++i) {
    const Vec<D> sv = Eigen::Map<const Vec<D>>(&r.sv[i * D]);
    sum += r.coef[i] * std::exp(-r.gamma * (x - sv).squaredNorm());
  }
  return sum;
}

// One cluster's training samples: positions, the D targets (deviation coordinates, then the
// speed), each sample's demonstration and whether it is the cluster's own (else a neighbour's
// near the shared face).
template <int D>
struct Targets {
  std::vector<Vec<D>> x;
  std::vector<double> y[D];
  std::vector<int> demo;
  std::vector<bool> own;
  std::vector<Vec<D>> dir;  // unit direction of the motion
};

// A deterministic, evenly spread subset of at most `cap` samples, leaving out demonstration
// `skip` (−1: none): it keeps the support vector count (and the microcontroller's cost per
// evaluation) bounded.
template <int D>
std::vector<int> spread_subset(const Targets<D>& t, int skip, std::size_t cap) {
  std::vector<int> pool;
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    if (t.demo[i] != skip) pool.push_back(int(i));
  }
  std::vector<int> chosen;
  const std::size_t n = std::min(cap, pool.size());
  for (std::size_t q = 0; q < n; ++q) chosen.push_back(pool[q * pool.size() / n]);
  return chosen;
}

// Adds, for every own sample among `chosen`, virtual samples shifted by ±offset along each
// direction perpendicular to its motion, with the sample's direction (and speed), and their
// deviations relative to the reference direction toward `target` at the shifted position.
// They teach the regressor that motion beside a demonstration runs parallel to it: without
// them the deviation, constant away from the samples, bends a motion beside them toward the
// local attractor (the reference directions fan out from it). `chosen` gets their indices.
template <int D>
Targets<D> with_lateral_copies(const Targets<D>& t, std::vector<int>* chosen, const Vec<D>& target,
                               double offset, double max_deviation) {
  Targets<D> out = t;
  const std::vector<int> base = *chosen;
  for (int i : base) {
    const std::size_t u = std::size_t(i);
    if (!t.own[u]) continue;
    const auto basis = roam::orthogonal_basis<double, D>(t.dir[u]);
    for (int axis = 1; axis < D; ++axis) {
      for (double side : {-1.0, 1.0}) {
        const Vec<D> x = t.x[u] + side * offset * Vec<D>(basis.col(axis));
        const Vec<D> to = target - x;
        if (to.norm() == 0) continue;
        auto d = deviation<D>(to.normalized(), t.dir[u]);
        if (d.norm() > max_deviation) d *= max_deviation / d.norm();
        out.x.push_back(x);
        for (int q = 0; q < D - 1; ++q) out.y[q].push_back(d[q]);
        out.y[D - 1].push_back(t.y[D - 1][u]);
        out.demo.push_back(t.demo[u]);
        out.own.push_back(false);
        out.dir.push_back(t.dir[u]);
        chosen->push_back(int(out.x.size()) - 1);
      }
    }
  }
  return out;
}

struct SvrSetting {
  double length_factor = 1, c = 1;  // RBF length scale relative to the cluster's spread; SVR C
};

// Fits output `out` on the samples `chosen`. The speed is regressed around the mean speed of
// those samples, so that away from the data the prediction falls back to that mean rather than
// to whatever offset the SVR found (`fallback` when there are none).
template <int D>
Regressor fit_output(const Targets<D>& t, const std::vector<int>& chosen, int out, double length,
                     double c, double epsilon, double target_scale, double fallback, bool centered) {
  std::vector<Vec<D>> xs;
  std::vector<double> ys;
  for (int i : chosen) {
    xs.push_back(t.x[std::size_t(i)]);
    ys.push_back(t.y[out][std::size_t(i)]);
  }
  double offset = 0;
  if (centered) {
    offset = ys.empty() ? fallback : std::accumulate(ys.begin(), ys.end(), 0.0) / double(ys.size());
    for (double& v : ys) v -= offset;
  }
  Regressor r = train_svr<D>(xs, ys, 1.0 / (2.0 * length * length), epsilon, c, target_scale);
  r.bias += offset;
  return r;
}

// Leave-one-demonstration-out cross-validation of (length scale, C) for output `out`: for every
// demonstration among the cluster's own samples, fit on the other demonstrations' samples (the
// same subset rule as the final fit) and predict that demonstration's own samples; the setting
// with the smallest summed absolute error wins (the benchmarks' RMSE is a mean of error norms,
// and the ε-SVR's loss is absolute too) (ties: the earlier candidate, the grids list
// the defaults first). Only the training demonstrations are used. Without two demonstrations
// to compare, `fallback`.
template <int D>
SvrSetting choose_by_cross_validation(const Targets<D>& t, int out, double base_length,
                                      std::size_t cap, const std::vector<double>& length_factors,
                                      const std::vector<double>& cs, double epsilon,
                                      double target_scale, bool centered, SvrSetting fallback) {
  std::vector<int> demos;
  for (std::size_t i = 0; i < t.x.size(); ++i) {
    if (t.own[i] && std::find(demos.begin(), demos.end(), t.demo[i]) == demos.end()) demos.push_back(t.demo[i]);
  }
  std::sort(demos.begin(), demos.end());
  if (demos.size() < 2 || length_factors.size() * cs.size() < 2) return fallback;
  std::vector<std::vector<int>> train(demos.size());
  for (std::size_t f = 0; f < demos.size(); ++f) train[f] = spread_subset(t, demos[f], cap);
  SvrSetting best = fallback;
  double best_error = std::numeric_limits<double>::infinity();
  for (double lf : length_factors) {
    for (double c : cs) {
      double error = 0;
      for (std::size_t f = 0; f < demos.size(); ++f) {
        const Regressor r = fit_output<D>(t, train[f], out, lf * base_length, c, epsilon, target_scale,
                                          0.0, centered);
        for (std::size_t i = 0; i < t.x.size(); ++i) {
          if (!t.own[i] || t.demo[i] != demos[f]) continue;
          const double e = predict<D>(r, t.x[i]) - t.y[out][i];
          error += std::abs(e);
        }
      }
      if (!(error >= best_error)) {
        best_error = error;
        best = SvrSetting{lf, c};
      }
    }
  }
  return best;
}

// The partition and tree: a fixed K, or the automatic choice.
template <int D>
Fit<D> choose_structure(const Prepared<D>& p, const LearnOptions& o) {
  Fit<D> fit;
  if (o.clusters > 0) {
    fit = fit_structure(p, o.clusters, o);
  } else {
    // Automatic: the fewest clusters whose local reference directions explain the motion
    // within φ_max (so the clip rarely bites); else the best seen.
    bool have = false;
    for (int k = o.min_clusters; k <= o.max_clusters; ++k) {
      Fit<D> f = fit_structure(p, k, o);
      if (!have || f.clipped < fit.clipped - 1e-12) {
        fit = f;
        have = true;
      }
      if (f.clipped <= o.auto_clip_tolerance) {
        fit = f;
        break;
      }
    }
  }
  return fit;
}

// The model of a structure: regions, local attractors, regressors.
template <int D>
ModelData build_model(const DemonstrationSet& set, const Prepared<D>& p, const Fit<D>& fit,
                      const LearnOptions& o) {
  const auto& centers = fit.clusters.centers;
  const auto& label = fit.clusters.label;
  const int k = int(centers.size());

  ModelData m;
  m.dimension = D;
  m.cluster_count = k;
  for (int j = 0; j < D; ++j) {
    m.position_mean.push_back(p.mean[j]);
    m.position_scale.push_back(p.scale[j]);
    m.attractor.push_back(p.attractor[j]);
  }
  double reach = (p.attractor - centers[fit.tree.root]).norm();
  for (std::size_t i = 0; i < p.samples.size(); ++i) {
    reach = std::max(reach, (p.samples[i].x - centers[label[i]]).norm());
  }
  for (int c = 0; c < k; ++c) {
    for (int j = 0; j < D; ++j) m.centers.push_back(centers[c][j]);
    for (int j = 0; j < D; ++j) m.local_attractor.push_back(fit.tree.local_attractor[c][j]);
    m.parent.push_back(fit.tree.parent[c]);
    reach = std::max(reach, (fit.tree.local_attractor[c] - centers[c]).norm());
    // A child's local attractor inside its parent's ball too: the parent's direction toward
    // that child's face (unit(ĉ_parent + ĉ_child)) then points into the ball at its border.
    if (fit.tree.parent[c] >= 0) {
      reach = std::max(reach, (fit.tree.local_attractor[c] - centers[fit.tree.parent[c]]).norm());
    }
  }
  m.region_radius = 1.15 * reach;
  m.shell_width = 0.5 * m.region_radius;
  m.gamma_power = o.gamma_power;
  m.max_deviation = o.max_deviation;
  m.min_speed = o.min_speed_fraction * p.median_speed;
  m.max_speed = 1.5 * p.max_speed;
  m.fade_radius = 0.04;

  // Regressors: each cluster learns from its own samples and those of its tree neighbours
  // close to the shared face, relative to its own reference direction.
  m.sv_begin.push_back(0);
  const std::size_t cap = std::size_t(std::max(o.max_training_points, 8));
  const std::size_t speed_cap = std::size_t(std::max(o.max_speed_training_points, 8));
  for (int c = 0; c < k; ++c) {
    Targets<D> t;
    double spread = 0;
    int own = 0;
    for (std::size_t i = 0; i < p.samples.size(); ++i) {
      const int l = label[i];
      bool take = l == c;
      if (!take && (fit.tree.parent[c] == l || fit.tree.parent[l] == c)) {
        const double half = 0.5 * (centers[l] - centers[c]).norm();
        take = plane_distance<D>(centers[c], centers[l], p.samples[i].x) < 0.3 * half;
      }
      if (!take) continue;
      const auto& s = p.samples[i];
      const Vec<D> to = fit.tree.local_attractor[c] - s.x;
      if (to.norm() == 0) continue;
      auto d = deviation<D>(to.normalized(), s.dir);
      if (d.norm() > o.max_deviation) d *= o.max_deviation / d.norm();
      t.x.push_back(s.x);
      for (int q = 0; q < D - 1; ++q) t.y[q].push_back(d[q]);
      t.y[D - 1].push_back(s.speed);
      t.demo.push_back(s.demo);
      t.own.push_back(l == c);
      t.dir.push_back(s.dir);
      if (l == c) {
        spread += (s.x - centers[c]).squaredNorm();
        ++own;
      }
    }
    spread = std::sqrt(spread / std::max(own, 1));
    const double base_length = std::max(spread, 0.05);
    for (int out = 0; out < D; ++out) {
      const bool is_speed = out == D - 1;
      SvrSetting setting{is_speed ? o.svr_speed_length_scale : o.svr_length_scale, o.svr_c};
      if (o.cross_validate) {
        setting = choose_by_cross_validation<D>(
            t, out, base_length, is_speed ? speed_cap : cap, is_speed ? o.cv_speed_length_scales : o.cv_length_scales,
            is_speed ? o.cv_speed_c : o.cv_c, is_speed ? o.svr_epsilon_speed : o.svr_epsilon_rad,
            is_speed ? p.median_speed : 1.0, is_speed, setting);
      }
      // The deviation learns from a subset of the samples and, for each own sample, virtual
      // copies shifted across the motion (section 6.6); the speed from a subset alone.
      const double offset = D == 2 ? o.lateral_offset_2d : o.lateral_offset_3d;
      const bool lateral = !is_speed && offset > 0;
      const std::size_t per_sample = lateral ? std::size_t(1 + 2 * (D - 1)) : 1;
      std::vector<int> chosen =
          spread_subset(t, -1, std::max<std::size_t>(1, (is_speed ? speed_cap : cap) / per_sample));
      const Targets<D> aug =
          lateral ? with_lateral_copies<D>(t, &chosen, fit.tree.local_attractor[c],
                                           offset * base_length, o.max_deviation)
                  : t;
      const Regressor r =
          fit_output<D>(aug, chosen, out, setting.length_factor * base_length, setting.c,
                        is_speed ? o.svr_epsilon_speed : o.svr_epsilon_rad, is_speed ? p.median_speed : 1.0,
                        is_speed ? p.median_speed : 0.0, is_speed);
      m.svr_gamma.push_back(r.gamma);
      m.svr_bias.push_back(r.bias);
      m.support_vectors.insert(m.support_vectors.end(), r.sv.begin(), r.sv.end());
      m.sv_coefficients.insert(m.sv_coefficients.end(), r.coef.begin(), r.coef.end());
      m.sv_begin.push_back(std::uint32_t(m.sv_coefficients.size()));
    }
  }

  m.training.source = set.source;
  m.training.data_hash = set.hash();
  m.training.end_shift = set.end_shift;  // the loader's shifts onto one end point, if any
  m.training.samples = int(p.samples.size());
  m.training.clipped_fraction = fit.clipped;
  m.training.seed = o.seed;
  m.training.clusters_option = o.clusters > 0 ? std::to_string(o.clusters) : "auto";
  m.training.sequence_gap = o.sequence_gap;
  if (!roam::model_is_valid(m.view<D>())) throw std::logic_error("learner produced an invalid model");
  return m;
}

template <int D>
ModelData learn_impl(const DemonstrationSet& set, const LearnOptions& o) {
  const Prepared<D> p = prepare<D>(set, o.isotropic_scale);
  return build_model<D>(set, p, choose_structure<D>(p, o), o);
}

// How closely the model's rollouts from the training demonstrations' starts retrace them: for
// each demonstration the symmetric mean nearest-point distance (metrics::chamfer_distance)
// between the rollout and the demonstration, over the demonstration's extent (its largest
// distance from its end); the mean over the demonstrations. A rollout cutting a spiral's inner
// turn, or leaving a demonstration for another's path, is far from points of the demonstration
// even where its own points lie on it. Explicit Euler at the demonstration's median sample
// interval, for at most three times its duration, until within 1% of the extent of the end.
template <int D>
double retrace_error(const ModelData& m, const DemonstrationSet& set) {
  const auto view = m.view<D>();
  double total = 0;
  int counted = 0;
  for (const Demonstration& d : set.demos) {
    const std::size_t n = d.size();
    if (n < 2 || d.end_position.size() != std::size_t(D)) continue;
    std::vector<double> steps;
    for (std::size_t i = 1; i < n; ++i) steps.push_back(d.t[i] - d.t[i - 1]);
    std::nth_element(steps.begin(), steps.begin() + std::ptrdiff_t(steps.size() / 2), steps.end());
    const double dt = steps[steps.size() / 2];
    const Vec<D> end = Eigen::Map<const Vec<D>>(d.end_position.data());
    double extent = 0;
    for (std::size_t i = 0; i < n; ++i) {
      extent = std::max(extent, (Eigen::Map<const Vec<D>>(&d.position[i * D]) - end).norm());
    }
    if (!(dt > 0) || !(extent > 0)) continue;
    const double duration = d.t[n - 1] - d.t[0];
    const long max_steps = std::min(100000L, long(std::ceil(3 * duration / dt)));
    metrics::Trajectory path{D, {}};
    Vec<D> x = Eigen::Map<const Vec<D>>(&d.position[0]);
    for (long k = 0; k <= max_steps; ++k) {
      for (int j = 0; j < D; ++j) path.x.push_back(x[j]);
      if ((x - end).norm() <= 0.01 * extent) break;
      const Vec<D> v = roam::evaluate_learned(view, x).velocity;
      if (!v.allFinite()) break;
      x += dt * v;
    }
    total += metrics::chamfer_distance(path, metrics::Trajectory{D, d.position}) / extent;
    ++counted;
  }
  return counted > 0 ? total / counted : 0.0;
}

// Held-out retrace error of learning with `o`: the training demonstrations split in two by
// alternation, each half learned and the other half retraced (retrace_error), the mean of both.
// Without two demonstrations: the in-sample retrace error of `model`.
template <int D>
double held_out_retrace_error(const DemonstrationSet& set, const LearnOptions& o, const ModelData& model) {
  if (set.demos.size() < 2) return retrace_error<D>(model, set);
  double total = 0;
  for (std::size_t fold = 0; fold < 2; ++fold) {
    DemonstrationSet train = set, test = set;
    train.demos.clear();
    test.demos.clear();
    for (std::size_t i = 0; i < set.demos.size(); ++i) (i % 2 == fold ? test : train).demos.push_back(set.demos[i]);
    total += retrace_error<D>(learn_impl<D>(train, o), test);
  }
  return total / 2;
}

// The partition's progress split with sequence_gap, and with finer_sequence_gap when that gives
// another structure of at most finer_gap_max_cell_ratio times the cells: the finer one is kept
// when learning with it retraces held-out training demonstrations more closely (ties: the
// coarser). Chosen on the training demonstrations alone (docs/algorithm.md §6.2). The second
// structure's regressors are fitted only when it differs from the first.
template <int D>
ModelData learn_selecting_gap(const DemonstrationSet& set, const LearnOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const Prepared<D> p = prepare<D>(set, o.isotropic_scale);
  const Fit<D> coarse_fit = choose_structure<D>(p, o);
  ModelData m = build_model<D>(set, p, coarse_fit, o);
  // The finer gap is a second opinion: whatever goes wrong on its way (a half of the
  // demonstrations too little to learn from, no valid tree for its structure) leaves the coarse
  // model, and learning never fails where the coarse gap succeeds.
  if (o.finer_sequence_gap > 0 && o.finer_sequence_gap < o.sequence_gap) {
    try {
      LearnOptions f = o;
      f.sequence_gap = o.finer_sequence_gap;
      // Each gap's structure by the same rule: the automatic choice of K runs again, since with
      // the finer splits a smaller K may explain the directions first (reusing the coarse K
      // would halve the time, but then Leaf_1 and 2D_messy-snake keep their coarse models).
      const Fit<D> fine_fit = choose_structure<D>(p, f);
      // More than a few cells more is not a misordered cell split but a partition shattered by
      // noise (kinesthetic recordings at rest): every cell costs table bytes and cycles.
      const bool compact = double(fine_fit.clusters.centers.size()) <=
                           o.finer_gap_max_cell_ratio * double(coarse_fit.clusters.centers.size());
      if (compact && (fine_fit.clusters.centers != coarse_fit.clusters.centers ||
                      fine_fit.tree.parent != coarse_fit.tree.parent)) {
        ModelData fine = build_model<D>(set, p, fine_fit, f);
        if (held_out_retrace_error<D>(set, f, fine) < held_out_retrace_error<D>(set, o, m)) m = std::move(fine);
      }
    } catch (const std::exception&) {
      // the coarse model stays
    }
  }
  m.training.training_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return m;
}

}  // namespace

ModelData learn_model(const DemonstrationSet& demos, const LearnOptions& options) {
  if (demos.dimension == 2) return learn_selecting_gap<2>(demos, options);
  if (demos.dimension == 3) return learn_selecting_gap<3>(demos, options);
  throw InputError(demos.source + ": only 2D and 3D demonstrations can be learned");
}

}  // namespace roam_host
