// The evaluations that freestanding_check.cpp (built with -fno-exceptions -fno-rtti and
// Eigen's no-malloc, no-I/O switches, as on a microcontroller) compares with a normal hosted
// build of this same code (freestanding_expected.cpp, run at build time): ROAM and the
// modulation baseline over the example scenes in float, double and Q16.16, at points around,
// between and inside the obstacles. Each value is recorded as its bit pattern (the velocity's
// coefficients, then the status), so "the same answers" means bit for bit.
#ifndef ROAM_TESTS_FREESTANDING_VALUES_HPP
#define ROAM_TESTS_FREESTANDING_VALUES_HPP

#include "example_scenes.hpp"

#include <roam/fixed_point.hpp>

#include <cstdint>
#include <cstring>

namespace roam_freestanding {

/// Appends the bits of the values to out[*n …] (out holds `capacity` entries).
struct Recorder {
  std::uint64_t* out;
  int capacity;
  int n = 0;
  void bits(std::uint64_t v) {
    if (n < capacity) out[n] = v;
    ++n;
  }
  void value(float v) {
    std::uint32_t b;
    std::memcpy(&b, &v, sizeof b);
    bits(b);
  }
  void value(double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    bits(b);
  }
  void value(roam::q16_16 v) { bits(std::uint32_t(v.raw())); }
  template <typename S, int D>
  void result(const roam::Result<S, D>& r) {
    for (int i = 0; i < D; ++i) value(r.velocity[i]);
    bits(r.status);
  }
};

template <typename S, int D, typename Scene>
void record_scene(const Scene& s, Recorder* rec) {
  roam::ModulationParams<S> mod;
  // A 5^D grid over [−4, 4]^D: points in free space, on both sides of surfaces, inside.
  constexpr int n = 5;
  int total = 1;
  for (int i = 0; i < D; ++i) total *= n;
  for (int idx = 0; idx < total; ++idx) {
    roam::Vector<S, D> x;
    int rest = idx;
    for (int i = 0; i < D; ++i) {
      x[i] = S(-4.0 + 8.0 * ((rest % n) + 0.3) / n);
      rest /= n;
    }
    rec->result(roam::evaluate(s, x));
    const roam::Vector<S, D> f = s.dynamics.evaluate(x);
    rec->result(roam::modulation_avoid(x, f, s.obstacles, mod));
  }
}

template <typename S>
void record_scalar(Recorder* rec) {
  record_scene<S, 2>(roam_test::ellipse_box_2d<S>(), rec);
  record_scene<S, 2>(roam_test::boundary_2d<S>(), rec);
  record_scene<S, 2>(roam_test::wide_radius_2d<S>(), rec);
  record_scene<S, 3>(roam_test::ellipsoid_3d<S>(), rec);
  record_scene<S, 3>(roam_test::mixed_3d<S>(), rec);
  record_scene<S, 3>(roam_test::hull_3d<S>(), rec);
}

/// Records every value; returns how many there are (more than `capacity`: only the first
/// `capacity` were written).
inline int record_all(std::uint64_t* out, int capacity) {
  Recorder rec{out, capacity};
  record_scalar<float>(&rec);
  record_scalar<double>(&rec);
  roam::reset_fixed_point_overflows();
  record_scalar<roam::q16_16>(&rec);
  rec.bits(roam::fixed_point_overflows());
  return rec.n;
}

}  // namespace roam_freestanding

#endif  // ROAM_TESTS_FREESTANDING_VALUES_HPP
