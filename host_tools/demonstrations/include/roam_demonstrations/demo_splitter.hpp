// roam_demonstrations/demo_splitter.hpp — cuts a recorded stream of tool positions into
// demonstrations, automatically (kinesthetic teaching: `roam record`).
//
//   roam_host::SplitterConfig c;  c.dimension = 2;  c.start_speed = 2.0;  c.rest_s = 0.5;
//   roam_host::DemoSplitter split(c);                 // InputError on a bad config
//   for (each sample) switch (split.push(t_s, x)) {   // t strictly increasing, x[dimension]
//     case roam_host::SplitEvent::ended: print(split.demos().back()); break;  ...
//   }
//   split.finish();                                   // end of recording (SIGINT, --duration-s)
//
// The speed is the mean velocity over the last `window_s`: |x(t) − x(t − W)| / W, with x(t − W)
// the oldest sample at most W old (a boxcar filter of the sample-to-sample velocities; one
// encoder count of noise gives at most count / W, a single bad sample raises it for one window).
//    The first window_s of a recording counts as at rest (a shorter span would make noise fast).
//  - A demonstration starts when the speed exceeds start_speed. It begins where the hand
//    started: window_s before the last sample whose speed was below rest_speed (that speed was
//    measured from there: the hand moved less than rest_speed · window_s in between; at most
//    max_preroll_s back). So the motion's first part, before the speed had built up, is kept,
//    at the cost of up to window_s of samples at (or nearly at) rest at the beginning.
//  - It ends once the speed has stayed below rest_speed (default start_speed / 2: hysteresis)
//    for rest_s. The rest tail is trimmed: the demonstration's last sample is the first one,
//    from where the speed fell below rest_speed, within rest_speed · window_s of where the tool
//    came to rest (the position when the rest was confirmed). A speed above rest_speed before
//    rest_s passed continues the same demonstration.
//  - A demonstration shorter than min_duration_s (or of fewer than 3 samples) is dropped
//    (SplitEvent::dropped): a bump, a glitch, a jump of the positions.
//  - After max_demos demonstrations (0: no limit) done() is true and samples are ignored.
//  - finish(): a demonstration in progress ends there (trimmed as above if it was resting) and is
//    kept if it is long enough: a recording stopped mid-motion keeps that motion.
// Times in the demonstrations start at 0 at their first sample (start_time_s() says when).
// Non-finite samples and times that do not increase are refused (InputError), never stored.
#ifndef ROAM_DEMONSTRATIONS_DEMO_SPLITTER_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_DEMO_SPLITTER_HPP_INCLUDED

#include <cstddef>
#include <deque>
#include <vector>

#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host {

struct SplitterConfig {
  int dimension = 2;            ///< 2 or 3
  double start_speed = 0.0;     ///< task units/s: faster starts a demonstration (> 0)
  double rest_speed = 0.0;      ///< task units/s: slower is at rest; 0: start_speed / 2
  double rest_s = 0.5;          ///< resting this long ends a demonstration (> 0)
  double window_s = 0.1;        ///< the speed's averaging window (> 0)
  double min_duration_s = 0.5;  ///< shorter demonstrations are dropped (>= 0)
  double max_preroll_s = 1.0;   ///< how far back a start may reach (>= window_s)
  int max_demos = 0;            ///< stop after this many (0: no limit)
};

enum class SplitEvent { none, started, ended, dropped };

class DemoSplitter {
 public:
  /// InputError naming the field when the config is out of range.
  explicit DemoSplitter(const SplitterConfig& config);

  /// One sample: time (s, strictly increasing) and position (`dimension` numbers).
  SplitEvent push(double t_s, const double* x);
  /// The end of the recording: a demonstration in progress ends here (none: there was none).
  SplitEvent finish();

  bool in_demo() const { return in_demo_; }
  /// max_demos reached: later samples are ignored.
  bool done() const { return config_.max_demos > 0 && int(demos_.size()) >= config_.max_demos; }
  /// The speed of the last sample (task units/s).
  double speed() const { return speed_; }
  const SplitterConfig& config() const { return config_; }
  /// The demonstrations kept, in order; velocities empty (the learner differences positions).
  const std::vector<Demonstration>& demos() const { return demos_; }
  /// When each kept demonstration's first sample was recorded (the push() time).
  const std::vector<double>& start_times_s() const { return start_times_; }
  /// The last dropped one (its duration, for a message).
  double last_dropped_duration_s() const { return dropped_duration_s_; }
  std::size_t dropped_count() const { return dropped_; }

 private:
  struct Sample {
    double t;
    double x[3];
    double speed;
  };
  double speed_of(const Sample& s) const;
  SplitEvent end_demo();

  SplitterConfig config_;
  std::deque<Sample> recent_;  // the last max_preroll_s (at least window_s) of samples
  std::vector<Sample> current_;
  bool in_demo_ = false;
  bool resting_ = false;
  std::size_t rest_index_ = 0;  // in current_: the first sample of the present rest
  double rest_start_t_ = 0.0;
  double speed_ = 0.0;
  double first_t_ = 0.0;  // the recording's first sample
  bool started_ = false;
  std::vector<Demonstration> demos_;
  std::vector<double> start_times_;
  double dropped_duration_s_ = 0.0;
  std::size_t dropped_ = 0;
};

/// A demonstration's length: the sum of the distances between consecutive samples.
double path_length(const Demonstration& demo, int dimension);

}  // namespace roam_host

#endif  // ROAM_DEMONSTRATIONS_DEMO_SPLITTER_HPP_INCLUDED
