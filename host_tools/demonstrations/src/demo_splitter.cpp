// The demonstration splitter of demo_splitter.hpp: a speed threshold with hysteresis, a
// pre-roll back to the last resting sample, a trimmed rest tail.
#include "roam_demonstrations/demo_splitter.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "roam_schema/errors.hpp"

namespace roam_host {

namespace {

void require(bool ok, const char* field, const std::string& what, double got) {
  if (ok) return;
  std::ostringstream s;
  s << "demonstration splitter: " << field << ": " << what << " (got " << got << ")";
  throw InputError(s.str());
}

double distance(const double* a, const double* b, int dimension) {
  double s = 0.0;
  for (int d = 0; d < dimension; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return std::sqrt(s);
}

}  // namespace

DemoSplitter::DemoSplitter(const SplitterConfig& config) : config_(config) {
  const SplitterConfig& c = config_;
  require(c.dimension == 2 || c.dimension == 3, "dimension", "must be 2 or 3", c.dimension);
  require(std::isfinite(c.start_speed) && c.start_speed > 0.0, "start_speed", "must be finite and > 0",
          c.start_speed);
  require(std::isfinite(c.rest_speed) && c.rest_speed >= 0.0 && c.rest_speed <= c.start_speed, "rest_speed",
          "must be finite, >= 0 and <= start_speed", c.rest_speed);
  require(std::isfinite(c.rest_s) && c.rest_s > 0.0, "rest_s", "must be finite and > 0", c.rest_s);
  require(std::isfinite(c.window_s) && c.window_s > 0.0, "window_s", "must be finite and > 0", c.window_s);
  require(std::isfinite(c.min_duration_s) && c.min_duration_s >= 0.0, "min_duration_s", "must be finite and >= 0",
          c.min_duration_s);
  require(std::isfinite(c.max_preroll_s) && c.max_preroll_s >= c.window_s, "max_preroll_s",
          "must be finite and >= window_s", c.max_preroll_s);
  require(c.max_demos >= 0, "max_demos", "must be >= 0", c.max_demos);
  if (config_.rest_speed == 0.0) config_.rest_speed = 0.5 * config_.start_speed;
}

double DemoSplitter::speed_of(const Sample& s) const {
  // The first window of a recording is at rest: a shorter span would make noise look fast.
  if (recent_.empty() || s.t - first_t_ < config_.window_s * (1.0 - 1e-9)) return 0.0;
  // The oldest sample at most window_s before s (recent_ holds the samples before s in order);
  // none that recent (a gap): the newest one.
  const double limit = config_.window_s * (1.0 + 1e-9) + 1e-12;
  const Sample* from = &recent_.back();
  for (const Sample& old : recent_) {
    if (s.t - old.t <= limit) {
      from = &old;
      break;
    }
  }
  return distance(s.x, from->x, config_.dimension) / (s.t - from->t);
}

SplitEvent DemoSplitter::push(double t_s, const double* x) {
  if (done()) return SplitEvent::none;
  require(std::isfinite(t_s), "t", "sample time must be finite", t_s);
  if (!recent_.empty()) {
    require(t_s > recent_.back().t, "t", "sample times must increase", t_s);
  }
  if (recent_.empty() && !started_) {
    first_t_ = t_s;
    started_ = true;
  }
  Sample s{t_s, {0.0, 0.0, 0.0}, 0.0};
  for (int d = 0; d < config_.dimension; ++d) {
    require(std::isfinite(x[d]), "x", "positions must be finite", x[d]);
    s.x[d] = x[d];
  }
  s.speed = speed_of(s);
  speed_ = s.speed;
  recent_.push_back(s);
  while (t_s - recent_.front().t > config_.max_preroll_s) recent_.pop_front();

  if (!in_demo_) {
    if (s.speed <= config_.start_speed) return SplitEvent::none;
    // The hand started where it rested: a window before the last resting sample k (its speed
    // was measured from there, so the hand moved less than rest_speed · window_s in between).
    std::size_t first = 0;
    for (std::size_t k = recent_.size() - 1; k-- > 0;) {
      if (recent_[k].speed >= config_.rest_speed) continue;
      first = k;
      while (first > 0 && recent_[k].t - recent_[first - 1].t <= config_.window_s * (1.0 + 1e-9) + 1e-12) --first;
      break;
    }
    current_.assign(recent_.begin() + std::ptrdiff_t(first), recent_.end());
    in_demo_ = true;
    resting_ = false;
    return SplitEvent::started;
  }
  current_.push_back(s);
  if (s.speed >= config_.rest_speed) {
    resting_ = false;
    return SplitEvent::none;
  }
  if (!resting_) {
    resting_ = true;
    rest_index_ = current_.size() - 1;
    rest_start_t_ = t_s;
  }
  if (t_s - rest_start_t_ < config_.rest_s) return SplitEvent::none;
  return end_demo();
}

SplitEvent DemoSplitter::finish() {
  if (!in_demo_) return SplitEvent::none;
  return end_demo();
}

SplitEvent DemoSplitter::end_demo() {
  in_demo_ = false;
  std::size_t last = current_.size() - 1;
  if (resting_) {
    // Trim the rest: end at the first sample of the rest close to where the tool came to rest.
    const double* rest_at = current_.back().x;
    const double close = config_.rest_speed * config_.window_s;
    for (std::size_t m = rest_index_; m < current_.size(); ++m) {
      if (distance(current_[m].x, rest_at, config_.dimension) <= close) {
        last = m;
        break;
      }
    }
  }
  // (stopped mid-motion, by finish(): nothing rests, every sample is kept)
  resting_ = false;
  const double duration = current_[last].t - current_.front().t;
  if (last + 1 < 3 || duration < config_.min_duration_s) {
    dropped_duration_s_ = duration;
    ++dropped_;
    current_.clear();
    return SplitEvent::dropped;
  }
  Demonstration demo;
  const double t0 = current_.front().t;
  for (std::size_t i = 0; i <= last; ++i) {
    demo.t.push_back(current_[i].t - t0);
    for (int d = 0; d < config_.dimension; ++d) demo.position.push_back(current_[i].x[d]);
  }
  demo.end_position.assign(demo.position.end() - config_.dimension, demo.position.end());
  demos_.push_back(std::move(demo));
  start_times_.push_back(t0);
  current_.clear();
  return SplitEvent::ended;
}

double path_length(const Demonstration& demo, int dimension) {
  double length = 0.0;
  const std::size_t d = std::size_t(dimension);
  for (std::size_t i = 1; i < demo.size(); ++i) {
    length += distance(&demo.position[(i - 1) * d], &demo.position[i * d], dimension);
  }
  return length;
}

}  // namespace roam_host
