#pragma once
// The calibration bench: small scenes on a case's own particle and contact settings,
// stepped by the engine's stepper (case_stepper), that measure what the cover makes of
// the configured contact law: the restitution a face or a corner realises on a wall and
// on a copy of the particle, and the tilt of gravity at which a particle resting face-on
// on a fixed copy (or a wall) slides or tips. docs/probe.md gives the methods.
#include <string>

#include "sipdem/geometry/cover.hpp"
#include "sipdem/geometry/decoration.hpp"
#include "sipdem/scenario/hopper_case.hpp"

namespace sipdem {

inline constexpr double probe_approach_speed = 0.1;    // m/s, normal speed of a drop before contact
inline constexpr double probe_gap_fraction = 0.05;     // initial gap of a drop, of d_s
inline constexpr int probe_drop_phases = 8;            // first-touch phases within a step a drop is averaged over
inline constexpr double probe_settle_time = 0.05;      // s at level gravity before a tilt starts
inline constexpr double probe_tilt_rate = 5.0;         // deg/s, the turning of gravity in an onset test
inline constexpr double probe_slide_fraction = 0.1;    // slide: centroid moved this fraction of d_s along the face
inline constexpr double probe_tip_rotation = 0.01;     // tip (roll, circles): host turned this many rad

// What a drop is made on: a long wall, or a free copy of the particle at rest; what an
// onset test rests on: a wall, or a fixed copy.
enum class ProbeTarget { wall, copy };

struct DropResult {
  double restitution = 0.0;   // -v_n(after) / v_n(before) of the centroids (relative, on a copy), mean over phases
  double restitution_min = 0.0, restitution_max = 0.0;  // its range over the phases
  double spin_after = 0.0;    // rad/s, the dropped particle's angular velocity after separation, mean
  double contact_time = 0.0;  // s, from the first touch to the last, mean
  int max_pairs = 0;          // most sub-sphere pairs touching at once
};

// Drops one particle at angle `angle` (0: a flat face down, pi/N: a vertex down) with
// probe_approach_speed, no gravity, from a gap of probe_gap_fraction d_s onto the target
// (a copy is turned by pi, a flat face up) and steps until it has separated. A contact
// of a few tens of steps rebounds differently with where in a step it begins, so the
// drop is repeated with the gap lengthened by 0, 1/P, ... (P-1)/P of a step's travel
// (P = probe_drop_phases) and averaged.
DropResult drop_test(const ResolvedCase& c, double angle, ProbeTarget target);

enum class OnsetMode { slide, tip, roll, none };  // roll: a circle's rotation; none: held to 90 deg
std::string to_string(OnsetMode m);

struct OnsetResult {
  double angle_deg = 0.0;     // tilt of gravity when the onset was detected
  OnsetMode mode = OnsetMode::none;
  double rate_deg_s = 0.0;    // the tilt rate used
};

// A particle resting face-on (angle 0) on the target, under gravity g = standard_gravity turned
// from the vertical at `rate_deg_s` after probe_settle_time at level: the tilt at which
// its centroid has moved probe_slide_fraction d_s along the face (slide) or it has turned
// by probe_tip_rotation (tip). On a copy the particle starts nested half a sub-sphere
// spacing downhill, where it would settle from a face-to-face start.
OnsetResult tilt_onset(const ResolvedCase& c, ProbeTarget target, double rate_deg_s = probe_tilt_rate);

struct ProbeReport {
  DropResult face_on_wall, corner_on_wall, face_on_copy, corner_on_copy;  // corner == face for a circle
  OnsetResult on_copy, on_wall;
  CoverGeometry envelope;  // the cover's envelope, union of discs, spacing and groove (cover.hpp)
};

// Every experiment above on the case's settings.
ProbeReport run_probe(const ResolvedCase& c);

}  // namespace sipdem
