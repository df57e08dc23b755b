#pragma once
// The hopper discharge as a scenario (scenario/run.hpp): walls, plug and exit line from
// the case, then fill -> settle -> discharge, with its stop rules.
#include <cstdint>
#include <vector>

#include "sipdem/scenario/clogging.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

// Rest criterion: the bed is at rest when its rms speed sqrt(2 KE / sum M) is below this
// fraction of sqrt(g d_eq), the speed scale of a grain falling through its own size
// (0.01 sqrt(g d_eq) = 1.7 mm/s for the default grains).
inline constexpr double rest_speed_fraction = 0.01;
// Filling drag c = M g / v_fill: grains fall at no more than v_fill while it is on.
inline constexpr double fill_terminal_speed = 0.3;  // m/s
inline constexpr double fill_min_time = 0.05;       // s
inline constexpr double fill_max_time = 3.0;        // s
inline constexpr double settle_min_time = 0.1;      // s without drag before opening
inline constexpr double settle_max_time = 2.0;      // s
// A grain whose centroid falls this many d_eq below the orifice plane has left.
inline constexpr double exit_depth_diameters = 5.0;

// Salt of the seed for the reinsertions' random streams (refill).
inline constexpr uint64_t refill_stream = 0x726566696c6cULL;

// The hopper's own state between steps (RunState::scene).
struct HopperScene {
  double phase_start = 0.0;  // s, start of the current phase
  double last_exit = 0.0;    // s, time of the latest exit (or of opening)
  double refill_level = 0.0; // m, the bed's top at opening: refill puts particles back below it
  // refill: the shapes of the exited particles not yet put back, in exit order, so each
  // comes back as itself (its species and size)
  std::vector<int32_t> refill_shapes;
  ClogState clog;            // the clogging protocol (clogging.unclog other than "none")
};

extern const Scenario hopper_scenario;

}  // namespace sipdem
