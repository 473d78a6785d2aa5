// cia402_options.hpp — the CiA 402 unit options `roam stream` and `roam drive-sim` share:
// --counts-per-turn (0x6064 position units per motor turn) and --vel-units-per-turn-per-s
// (0x60FF/0x606C velocity units per turn/s), declared and checked once.
#ifndef ROAM_CLI_CIA402_OPTIONS_HPP_INCLUDED
#define ROAM_CLI_CIA402_OPTIONS_HPP_INCLUDED

#include <CLI/CLI.hpp>
#include <cmath>
#include <sstream>
#include <string>

#include "roam_schema/errors.hpp"

namespace roam_cli {

struct Cia402Units {
  double counts_per_turn = 4096.0;
  double vel_units_per_turn_per_s = 4096.0;
};

inline void add_cia402_unit_options(CLI::App* command, Cia402Units* units) {
  command->add_option("--counts-per-turn", units->counts_per_turn, "cia402: position units (0x6064) per motor turn")
      ->capture_default_str();
  command->add_option("--vel-units-per-turn-per-s", units->vel_units_per_turn_per_s,
                      "cia402: velocity units (0x60FF, 0x606C) per turn/s")
      ->capture_default_str();
}

/// Both finite and > 0, else an InputError naming the option.
inline void check_cia402_units(const Cia402Units& units) {
  const struct {
    double value;
    const char* option;
  } checks[] = {{units.counts_per_turn, "--counts-per-turn"},
                {units.vel_units_per_turn_per_s, "--vel-units-per-turn-per-s"}};
  for (const auto& c : checks) {
    if (!(std::isfinite(c.value) && c.value > 0.0)) {
      std::ostringstream s;
      s << c.option << ": must be a finite number > 0 (got " << c.value << ")";
      throw roam_host::InputError(s.str());
    }
  }
}

}  // namespace roam_cli

#endif  // ROAM_CLI_CIA402_OPTIONS_HPP_INCLUDED
