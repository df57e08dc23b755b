#pragma once
// The hopper discharge as data plus a small driver: walls, plug and exit line from the
// case, then fill -> settle -> discharge, with stop rules. Results leave through
// callbacks; the library itself writes nothing.
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

enum class Phase { fill, settle, discharge };
std::string to_string(Phase p);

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
inline constexpr double regroup_staleness = 0.75;   // list_staleness at which a due regroup (removal, re-sort) runs
inline constexpr int64_t sort_interval_builds = 16; // neighbour-list builds between spatial re-sorts
// A grain whose centroid falls this many d_eq below the orifice plane has left.
inline constexpr double exit_depth_diameters = 5.0;
// Overlap beyond this fraction of d_s means the integration has failed (guard).
inline constexpr double overlap_guard_fraction = 0.5;

struct SeriesRow {
  double t;              // s since the start of filling
  Phase phase;
  double kinetic_energy; // J
  int64_t contacts;      // touching sub-sphere pairs, particle-particle
  int64_t wall_contacts; // touching sub-sphere-wall pairs
  double max_overlap_ds; // largest overlap / d_s
  double voidage;        // 1 - solid area / hopper area below the free surface
  int in_bed;
  int discharged;
  double max_dzeta_ds;   // largest |dzeta| / d_s of the sub-spheres (siphpm)
  double mean_dzeta_ds;  // mean |dzeta| / d_s
  double orifice_voidage = 1.0;  // voidage of the box |x| < D_o/2, 0 < y < D_o (measure/fields.hpp)
  // The same two on the envelope basis: each particle occupies its cover's envelope area
  // A_env (geometry/cover.hpp) instead of its nominal area A.
  double envelope_voidage = 1.0;
  double envelope_orifice_voidage = 1.0;
};

struct ExitEvent {
  double t;           // s since opening
  int discharged;     // count so far
  double mass;        // kg so far
  double fraction;    // discharged / particles in the bed at opening
};

struct Progress {
  Phase phase;
  double t;           // s since the start of filling
  double t_open;      // s of opening, < 0 before
  int in_bed, discharged, inserted;
  int64_t steps;
};

// A snapshot of the world handed to the frame writers every output.frame_interval.
struct FrameInfo {
  int index;          // 0, 1, 2, ...
  double t;           // s since the start of filling
  Phase phase;
  double t_open;      // s, < 0 before opening
  int discharged, inserted;
};

struct HopperCallbacks {
  std::function<void(const SeriesRow&)> series;
  std::function<void(const World&, const FrameInfo&)> frame;  // every output.frame_interval (if > 0)
  std::function<void(const ExitEvent&)> exit;
  std::function<void(const Progress&)> progress;   // every few hundred steps
  std::function<void(const std::string&)> note;    // a line worth telling the user
};

struct HopperResult {
  int inserted = 0, discharged = 0, in_bed = 0;
  int64_t steps = 0;
  int64_t subsphere_steps = 0;   // sum over steps of the sub-sphere count
  int64_t neighbor_builds = 0;
  double t_end = 0.0;            // s since the start of filling
  double t_open = -1.0;          // s, when the plug was removed (-1: never)
  double settle_rms_speed = 0.0; // m/s at opening
  double voidage_at_opening = 0.0;
  bool clogged = false;
  std::string stop_reason;       // "empty", "clogged", "end_time"
  std::vector<double> exit_times;  // s since opening, ascending
  double max_overlap_ds = 0.0;   // over all series rows
  double max_dzeta_ds = 0.0;     // over all series rows (siphpm)
  uint64_t fingerprint = 0;      // of the exit times and the final state (measure/fingerprint.hpp)
};

// Thrown when the guard finds non-finite state or an overlap beyond the bound.
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The complete state of a hopper run between two steps: what a checkpoint must hold to
// continue the run bit for bit. io/checkpoint.cpp writes every field (and those of World
// and Stepper) one by one: a new field must be added there too, with a new format version.
struct HopperState {
  World world;
  Stepper stepper;
  Phase phase = Phase::fill;
  double phase_start = 0.0;    // s
  double next_series = 0.0;    // s, time of the next series row
  double next_frame = 0.0;     // s, time of the next frame
  int next_frame_index = 0;
  double last_exit = 0.0;      // s, time of the latest exit (or of opening)
  int64_t pending_since = -1;  // step of the oldest exit not yet removed from the world
  std::vector<char> counted;   // per host: its exit has been recorded
  HopperResult result;         // counts, exit times and figures so far
  bool done = false;
};

// Builds the hopper, pours the charge and prepares the first step.
HopperState start_hopper(const ResolvedCase& c);

// Runs until the stop rules end the run (state.done) or `max_steps` more steps have
// been taken (< 0: no limit), emitting series rows, exits, frames and progress.
void advance_hopper(HopperState& state, const ResolvedCase& c, const HopperCallbacks& cb, int64_t max_steps = -1);

// start_hopper + advance_hopper to the end.
HopperResult run_hopper(const ResolvedCase& c, const HopperCallbacks& cb);

}  // namespace sipdem
