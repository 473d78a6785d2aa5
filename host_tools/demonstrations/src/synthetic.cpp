// Synthetic demonstrations (synthetic.hpp): a dense path per demo, resampled by arc length with
// a speed profile that ends at rest.
#include "roam_demonstrations/synthetic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "roam_schema/errors.hpp"

namespace roam_host {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.01;
constexpr double kStartRadius = 10.0, kOuterRadius = 50.0;

// splitmix64: portable, seeded, the same numbers everywhere.
struct Rng {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double gaussian() {  // Box–Muller
    const double u = 1.0 - uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * kPi * v);
  }
};

using Path = std::vector<std::array<double, 2>>;

void line(Path& p, double r0, double r1, double angle, int n) {
  for (int i = 1; i <= n; ++i) {
    const double r = r0 + (r1 - r0) * double(i) / double(n);
    p.push_back({r * std::cos(angle), r * std::sin(angle)});
  }
}

Path outward_path(double start_angle, double sweep) {
  Path p{{kStartRadius * std::cos(start_angle), kStartRadius * std::sin(start_angle)}};
  line(p, kStartRadius, kOuterRadius, start_angle, 800);
  for (int i = 1; i <= 800; ++i) {
    const double a = start_angle + sweep * double(i) / 800.0;
    p.push_back({kOuterRadius * std::cos(a), kOuterRadius * std::sin(a)});
  }
  line(p, kOuterRadius, 0.0, start_angle + sweep, 1000);
  // Round the two corners: a moving average whose window shrinks toward the ends keeps the
  // start, the end and the straight parts where they are.
  const int n = int(p.size()), h = 60;
  Path smooth(p.size());
  for (int i = 0; i < n; ++i) {
    const int w = std::min({h, i, n - 1 - i});
    std::array<double, 2> s{0.0, 0.0};
    for (int j = i - w; j <= i + w; ++j) {
      s[0] += p[std::size_t(j)][0];
      s[1] += p[std::size_t(j)][1];
    }
    smooth[std::size_t(i)] = {s[0] / double(2 * w + 1), s[1] / double(2 * w + 1)};
  }
  return smooth;
}

Path spiral_path(double start_angle) {
  Path p;
  const int n = 4000;
  for (int i = 0; i <= n; ++i) {
    const double phi = 4.0 * kPi * double(i) / double(n);
    const double r = kOuterRadius * (1.0 - phi / (4.0 * kPi));
    p.push_back({r * std::cos(start_angle + phi), r * std::sin(start_angle + phi)});
  }
  return p;
}

// Samples the path at `count` points: arc length s(τ) ∝ ∫ sin(π(0.15 + 0.85τ)), a speed that
// starts at 45% of its peak and falls to zero at the end.
Demonstration sample(const Path& path, int count, Rng& rng, double noise) {
  std::vector<double> length(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) {
    length[i] = length[i - 1] + std::hypot(path[i][0] - path[i - 1][0], path[i][1] - path[i - 1][1]);
  }
  const auto g = [](double tau) { return std::cos(0.15 * kPi) - std::cos(kPi * (0.15 + 0.85 * tau)); };
  Demonstration d;
  std::size_t seg = 1;
  for (int i = 0; i < count; ++i) {
    const double s = length.back() * g(double(i) / double(count - 1)) / g(1.0);
    while (seg + 1 < path.size() && length[seg] < s) ++seg;
    const double span = length[seg] - length[seg - 1];
    const double f = span > 0 ? std::clamp((s - length[seg - 1]) / span, 0.0, 1.0) : 0.0;
    for (int c = 0; c < 2; ++c) {
      double x = path[seg - 1][std::size_t(c)] + f * (path[seg][std::size_t(c)] - path[seg - 1][std::size_t(c)]);
      if (i + 1 < count && noise > 0) x += noise * rng.gaussian();
      d.position.push_back(x);
    }
    d.t.push_back(kDt * double(i));
  }
  d.velocity.assign(d.position.size(), 0.0);
  for (std::size_t i = 0; i + 1 < d.t.size(); ++i) {
    for (std::size_t c = 0; c < 2; ++c) {
      d.velocity[i * 2 + c] = (d.position[(i + 1) * 2 + c] - d.position[i * 2 + c]) / (d.t[i + 1] - d.t[i]);
    }
  }
  d.end_position.assign(d.position.end() - 2, d.position.end());
  return d;
}

}  // namespace

SyntheticShape parse_synthetic_shape(const std::string& text) {
  if (text == "outward") return SyntheticShape::outward;
  if (text == "spiral") return SyntheticShape::spiral;
  throw InputError("--shape: expected outward or spiral (got \"" + text + "\")");
}

const char* to_string(SyntheticShape shape) {
  return shape == SyntheticShape::outward ? "outward" : "spiral";
}

DemonstrationSet synthetic_demonstrations(const SyntheticOptions& o) {
  if (o.demos < 1 || o.demos > 12) throw InputError("--demos: expected 1..12 demonstrations");
  if (o.samples < 20 || o.samples > 100000) throw InputError("--samples: expected 20..100000 samples");
  if (!(o.noise >= 0) || !std::isfinite(o.noise)) throw InputError("--noise: expected a finite number >= 0");
  if (!(o.spacing_deg >= 0) || !(o.spacing_deg * double(o.demos) <= 360.0)) {
    throw InputError("--spacing: expected an angle >= 0 whose demos fit in 360 degrees");
  }
  Rng rng{o.seed * 0x2545f4914f6cdd1dull + 0x1234567ull};
  DemonstrationSet set;
  set.dimension = 2;
  set.source = std::string("synthetic:") + to_string(o.shape);
  for (int i = 0; i < o.demos; ++i) {
    const double spacing = o.spacing_deg > 0 ? o.spacing_deg * kPi / 180.0
                           : o.shape == SyntheticShape::outward ? 2.0 * kPi / double(o.demos)
                                                                : 20.0 * kPi / 180.0;
    const double angle = spacing * double(i) + 0.05 * spacing * (2.0 * rng.uniform() - 1.0);
    const Path path = o.shape == SyntheticShape::outward ? outward_path(angle, 0.5 * spacing) : spiral_path(angle);
    set.demos.push_back(sample(path, o.samples, rng, o.noise));
  }
  return set;
}

}  // namespace roam_host
