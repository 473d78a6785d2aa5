// roam/port/sim/plant.hpp — the motor both simulated drives (odrive_sim.hpp, cia402_sim.hpp)
// share: the velocity follows a target with a first-order lag and an optional acceleration
// limit, the position integrates it, in fixed substeps of at most 0.5 ms. Units are the
// drive's own (turns for the ODrive model, position/velocity units for CiA 402).
//
//   VelocityPlant p;  p.reset(pos0);
//   p.advance(now_us, [&](double h) { p.integrate(h, PlantInput{target, tau, accel, true}); });
//
// The first advance() only starts the clock. No heap.
#ifndef ROAM_PORT_SIM_PLANT_HPP_INCLUDED
#define ROAM_PORT_SIM_PLANT_HPP_INCLUDED

#include <cstdint>

namespace roam::port::sim {

/// What drives the motor during one substep.
struct PlantInput {
  double target = 0.0;                ///< velocity target
  double tau_s = 0.1;                 ///< lag time constant; ≤ the substep: the target at once
  double accel = 0.0;                 ///< acceleration limit (velocity units per s), if limited
  bool limited = false;               ///< apply `accel`
  double pos_per_vel = 1.0;           ///< position units per velocity unit · s
};

class VelocityPlant {
 public:
  /// An unpowered motor coasts down with this time constant.
  static constexpr double kCoastTimeConstantS = 0.1;
  static constexpr std::int64_t kMaxSubstepUs = 500;

  /// At rest at `pos`; the clock restarts at the next advance().
  void reset(double pos) {
    pos_ = pos;
    vel_ = 0.0;
    have_time_ = false;
  }
  /// Moves the motor to `pos` (velocity kept).
  void set_pos(double pos) { pos_ = pos; }
  /// Moves the motor to `pos` at `vel` (something outside the model moves it: a hand).
  void set_state(double pos, double vel) {
    pos_ = pos;
    vel_ = vel;
  }
  /// Restarts the clock only (the motor keeps its state).
  void restart_clock() { have_time_ = false; }

  /// Integrates up to now_us: substep(h) per substep of h seconds (it calls integrate() and
  /// may change the caller's state between substeps). False when this call only started the
  /// clock.
  template <class Substep>
  bool advance(std::int64_t now_us, Substep&& substep) {
    if (!have_time_) {
      t_us_ = now_us;
      have_time_ = true;
      return false;
    }
    while (t_us_ < now_us) {
      const std::int64_t h_us = now_us - t_us_ < kMaxSubstepUs ? now_us - t_us_ : kMaxSubstepUs;
      substep(double(h_us) * 1e-6);
      t_us_ += h_us;
    }
    return true;
  }

  /// One substep of h seconds.
  void integrate(double h, const PlantInput& in) {
    double dv = in.tau_s > h ? (in.target - vel_) * h / in.tau_s : in.target - vel_;
    if (in.limited) {
      const double max_dv = in.accel * h;
      dv = dv > max_dv ? max_dv : (dv < -max_dv ? -max_dv : dv);
    }
    vel_ += dv;
    pos_ += vel_ * in.pos_per_vel * h;
  }

  double pos() const { return pos_; }
  double vel() const { return vel_; }

 private:
  double pos_ = 0.0;
  double vel_ = 0.0;
  std::int64_t t_us_ = 0;
  bool have_time_ = false;
};

}  // namespace roam::port::sim

#endif  // ROAM_PORT_SIM_PLANT_HPP_INCLUDED
