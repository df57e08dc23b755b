#pragma once
// A run of one scenario (a container and its protocol) as data plus a small driver. The
// driver owns what every container shares: the step, the output schedule (series rows,
// frames, progress), the guard, the removal of exited hosts with the spatial re-sort,
// and the final fingerprint. A scenario (struct Scenario below) brings its walls and
// charge, its phase changes, its exits, its stop rule, its own series fields and the
// state it keeps between steps. Results leave through callbacks; the library writes nothing.
#include <any>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sipdem/io/byte_codec.hpp"
#include "sipdem/measure/bed.hpp"
#include "sipdem/measure/heap.hpp"
#include "sipdem/measure/outlet_profile.hpp"
#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

enum class Phase { fill, settle, discharge };
std::string to_string(Phase p);

inline constexpr double regroup_staleness = 0.75;   // list_staleness at which a due regroup (removal, re-sort) runs
inline constexpr int64_t sort_interval_builds = 16; // neighbour-list builds between spatial re-sorts
// Overlap beyond this fraction of d_s means the integration has failed (guard).
inline constexpr double overlap_guard_fraction = 0.5;

struct SeriesRow {
  double t;              // s since the start of filling
  Phase phase;
  double kinetic_energy; // J
  int64_t contacts;      // touching sub-sphere pairs, particle-particle
  int64_t wall_contacts; // touching sub-sphere-wall pairs
  double max_overlap_ds; // largest overlap / d_s
  double voidage;        // 1 - solid area / container area below the free surface
  int in_bed;
  int discharged;
  double max_dzeta_ds;   // largest |dzeta| / d_s of the sub-spheres (siphpm)
  double mean_dzeta_ds;  // mean |dzeta| / d_s
  double orifice_voidage = 1.0;  // voidage of the box |x| < D_o/2, 0 < y < D_o (measure/fields.hpp)
  // The same two on the envelope basis: each particle occupies its cover's envelope area
  // A_env (geometry/cover.hpp) instead of its nominal area A.
  double envelope_voidage = 1.0;
  double envelope_orifice_voidage = 1.0;
  int reinserted = 0;    // particles put back on top of the bed so far (refill)
  // Mixtures only: the Lacey index of the bed (measure/mixing.hpp; NaN where undefined).
  std::optional<double> mixing_index{};
};

struct ExitEvent {
  double t;           // s since opening
  int discharged;     // count so far
  double mass;        // kg so far
  double fraction;    // discharged / particles in the bed at opening
  std::vector<int> species_discharged;  // mixtures only: the count so far of each species
};

// A grain of the arch that ended an avalanche (scenario/arch.hpp), at the clog's detection.
struct ArchGrain {
  int32_t id;         // host id (insertion index)
  double x, y;        // centroid, m
  double angle;       // rad
};

// One avalanche of the clogging protocol: from the opening or the start of the
// perturbation that broke the previous clog, to its last exit (or the perturbation's end
// when no grain left), then clogged until the next perturbation. Times since opening.
struct Avalanche {
  double start, end;     // s
  int size;              // exits
  double clog_duration;  // s from `end` to the perturbation that broke the clog
  std::vector<ArchGrain> arch = {};  // left end to right end; empty where no chain spans the orifice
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

struct RunCallbacks {
  std::function<void(const SeriesRow&)> series;
  std::function<void(const World&, const FrameInfo&)> frame;  // every output.frame_interval (if > 0)
  std::function<void(const ExitEvent&)> exit;
  std::function<void(const Progress&)> progress;   // every few hundred steps
  std::function<void(const std::string&)> note;    // a line worth telling the user
};

struct RunResult {
  int inserted = 0, discharged = 0, in_bed = 0;
  int reinserted = 0;            // exited particles put back on top of the bed (refill)
  int64_t steps = 0;
  int64_t subsphere_steps = 0;   // sum over steps of the sub-sphere count
  int64_t neighbor_builds = 0;
  double t_end = 0.0;            // s since the start of filling
  double t_open = -1.0;          // s, when the plug was removed (-1: never)
  double settle_rms_speed = 0.0; // m/s at opening
  double voidage_at_opening = 0.0;
  bool clogged = false;
  std::string stop_reason;       // "empty", "clogged", "avalanches", "end_time"
  std::vector<double> exit_times;  // s since opening, ascending
  std::vector<int32_t> exit_species;  // the species of each exit, in the same order
  double discharged_mass = 0.0;    // kg, of the exits so far
  std::vector<Avalanche> avalanches;  // those ended by a clog (clogging protocol)
  OutletSums outlet;             // samples of the outlet profile (scenario/silo_measures.hpp)
  ResidualHeap heap;             // at the stop of a flat-bottomed silo without refill
  double max_overlap_ds = 0.0;   // over all series rows
  double max_dzeta_ds = 0.0;     // over all series rows (siphpm)
  uint64_t fingerprint = 0;      // of the exit times and the final state (measure/fingerprint.hpp)
};

// Thrown when the guard finds non-finite state or an overlap beyond the bound.
struct NumericalFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Scenario;

// The complete state of a run between two steps: what a checkpoint must hold to continue
// the run bit for bit. io/checkpoint.cpp writes every field (and those of World and
// Stepper) one by one, and the scenario's own state through its hooks: a new field must
// be added there too, with a new format version.
struct RunState {
  const Scenario* scenario = nullptr;
  World world;
  Stepper stepper;
  Phase phase = Phase::fill;
  double next_series = 0.0;    // s, time of the next series row
  double next_frame = 0.0;     // s, time of the next frame
  int next_frame_index = 0;
  int64_t pending_since = -1;  // step of the oldest exit not yet removed from the world
  std::vector<char> counted;   // per host: its exit has been recorded (removed at the next regroup)
  RunResult result;            // counts, exit times and figures so far
  bool done = false;
  std::any scene;              // the scenario's own state (its type is the scenario's)
};

// A container and its protocol, as plain functions the driver calls. A new scenario is
// a new file under scenario/ defining one of these, listed in scenarios.cpp.
struct Scenario {
  const char* name;  // recorded in checkpoints
  // Walls, charge, stepper (case_stepper plus the scene's neighbour box and drag), the
  // first phase and the scene state; the driver then prepares the first step.
  void (*set_up)(RunState& st, const ResolvedCase& c);
  // At every series row, after it is emitted: phase changes.
  void (*at_series)(RunState& st, const ResolvedCase& c, const BedState& bed, const SeriesRow& row,
                    const RunCallbacks& cb);
  // After every step: exits (mark `counted`, record them in the result, set
  // pending_since).
  void (*after_step)(RunState& st, const ResolvedCase& c, const RunCallbacks& cb);
  // At every regroup, after the exited hosts are dropped and before the neighbour list is
  // rebuilt: hosts the scenario adds (reinsertions).
  void (*at_regroup)(RunState& st, const ResolvedCase& c);
  // Before every step: the protocol's actions due now (a perturbation) and the reason to
  // stop now ("" to go on); may set result.clogged.
  std::string (*stop_rule)(RunState& st, const ResolvedCase& c);
  // The scenario's fields of a series row (voidages).
  void (*series_fields)(const RunState& st, const ResolvedCase& c, const BedState& bed, SeriesRow& row);
  // Its own state in checkpoints.
  void (*put_scene)(ByteWriter& w, const RunState& st);
  void (*get_scene)(ByteReader& r, RunState& st);
};

// Sets up the case's scenario (scenarios.hpp) and prepares the first step.
RunState start_run(const ResolvedCase& c);

// Runs until the stop rule ends the run (state.done) or `max_steps` more steps have
// been taken (< 0: no limit), emitting series rows, exits, frames and progress.
void advance_run(RunState& state, const ResolvedCase& c, const RunCallbacks& cb, int64_t max_steps = -1);

// start_run + advance_run to the end.
RunResult run_to_end(const ResolvedCase& c, const RunCallbacks& cb);

}  // namespace sipdem
