// roam_demonstrations/demo_player.hpp — demonstrations played back in real time, as a person's
// hand would move a robot along them (`roam drive-sim --play`, the counterpart of
// demo_splitter.hpp).
//
//   roam_host::DemoPlayer play(set, {/*start_delay_s*/ 1.0, /*pause_s*/ 1.0});
//   double x[3], v[3];  int demo;
//   const roam_host::PlayPhase p = play.at(t_s, x, v, &demo);   // t_s: seconds since the start
//
// The schedule: demonstration k plays from start_s(k) to end_s(k), at its own times (its first
// sample's t is its start); start_s(0) = start_delay_s, start_s(k+1) = end_s(k) + pause_s.
// Between samples the position is interpolated linearly and the velocity is the segment's.
// Before the first: the first demonstration's start, at rest (waiting). During a pause: its
// first half at the end just played, its second half at the next start (pausing: the hand
// lifts the arm back, a jump of the positions that a recorder drops as too short; the
// velocity is zero). After the last: its end, at rest (done).
#ifndef ROAM_DEMONSTRATIONS_DEMO_PLAYER_HPP_INCLUDED
#define ROAM_DEMONSTRATIONS_DEMO_PLAYER_HPP_INCLUDED

#include <vector>

#include "roam_demonstrations/demonstrations.hpp"

namespace roam_host {

struct PlayerConfig {
  double start_delay_s = 1.0;  ///< before the first demonstration (>= 0)
  double pause_s = 1.0;        ///< between demonstrations (>= 0)
};

enum class PlayPhase { waiting, playing, pausing, done };

class DemoPlayer {
 public:
  /// InputError (naming the source file) for an empty set or a bad config; the set's
  /// demonstrations are copied.
  DemoPlayer(const DemonstrationSet& set, const PlayerConfig& config);

  /// Position and velocity (dimension() each) at t_s; *demo = the demonstration playing, the
  /// last one played (pausing, done) or 0 (waiting).
  PlayPhase at(double t_s, double* x, double* v, int* demo) const;

  int dimension() const { return set_.dimension; }
  int count() const { return int(set_.demos.size()); }
  double start_s(int k) const { return start_[std::size_t(k)]; }
  double end_s(int k) const;
  const Demonstration& demo(int k) const { return set_.demos[std::size_t(k)]; }

 private:
  DemonstrationSet set_;
  PlayerConfig config_;
  std::vector<double> start_;
};

}  // namespace roam_host

#endif  // ROAM_DEMONSTRATIONS_DEMO_PLAYER_HPP_INCLUDED
