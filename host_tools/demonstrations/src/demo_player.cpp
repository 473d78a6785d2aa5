// Real-time playback of demonstrations (demo_player.hpp).
#include "roam_demonstrations/demo_player.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "roam_schema/errors.hpp"

namespace roam_host {

DemoPlayer::DemoPlayer(const DemonstrationSet& set, const PlayerConfig& config) : set_(set), config_(config) {
  if (set_.demos.empty()) throw InputError(set_.source + ": no demonstrations to play");
  if (!(std::isfinite(config.start_delay_s) && config.start_delay_s >= 0.0)) {
    throw InputError("demonstration player: start delay must be finite and >= 0");
  }
  if (!(std::isfinite(config.pause_s) && config.pause_s >= 0.0)) {
    throw InputError("demonstration player: pause must be finite and >= 0");
  }
  double s = config.start_delay_s;
  for (const Demonstration& d : set_.demos) {
    if (d.size() < 1 || d.position.size() != d.size() * std::size_t(set_.dimension)) {
      throw InputError(set_.source + ": a demonstration without samples");
    }
    start_.push_back(s);
    s += (d.t.back() - d.t.front()) + config.pause_s;
  }
}

double DemoPlayer::end_s(int k) const {
  const Demonstration& d = demo(k);
  return start_s(k) + (d.t.back() - d.t.front());
}

PlayPhase DemoPlayer::at(double t_s, double* x, double* v, int* demo_index) const {
  const std::size_t dim = std::size_t(set_.dimension);
  for (std::size_t c = 0; c < dim; ++c) v[c] = 0.0;
  const auto hold = [&](int k, bool at_end) {
    const Demonstration& d = demo(k);
    const double* p = d.position.data() + (at_end ? (d.size() - 1) * dim : 0);
    for (std::size_t c = 0; c < dim; ++c) x[c] = p[c];
  };
  if (t_s < start_s(0)) {
    *demo_index = 0;
    hold(0, false);
    return PlayPhase::waiting;
  }
  // the last demonstration that has started
  int k = 0;
  while (k + 1 < count() && t_s >= start_s(k + 1)) ++k;
  *demo_index = k;
  if (t_s > end_s(k)) {
    if (k + 1 == count()) {
      hold(k, true);
      return PlayPhase::done;
    }
    const bool second_half = t_s >= 0.5 * (end_s(k) + start_s(k + 1));
    if (second_half) hold(k + 1, false);
    else hold(k, true);
    return PlayPhase::pausing;
  }
  const Demonstration& d = demo(k);
  const double tau = d.t.front() + (t_s - start_s(k));
  // the segment [i, i+1] holding tau
  const std::size_t i = std::size_t(std::upper_bound(d.t.begin(), d.t.end(), tau) - d.t.begin());
  if (i == 0 || i >= d.size()) {
    hold(k, i >= d.size());
    return PlayPhase::playing;
  }
  const double t0 = d.t[i - 1], t1 = d.t[i];
  const double a = (tau - t0) / (t1 - t0);
  for (std::size_t c = 0; c < dim; ++c) {
    const double p0 = d.position[(i - 1) * dim + c], p1 = d.position[i * dim + c];
    x[c] = p0 + a * (p1 - p0);
    v[c] = (p1 - p0) / (t1 - t0);
  }
  return PlayPhase::playing;
}

}  // namespace roam_host
