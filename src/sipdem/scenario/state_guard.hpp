#pragma once
// The cheap per-step guard against a blown-up integration: non-finite poses or
// velocities, or speeds no grain in the hopper can reach, stop the run with the host,
// the step and the likely cause named, before the bad state reaches a checkpoint.
#include <cstdint>

#include "sipdem/physics/free_motion.hpp"
#include "sipdem/scenario/hopper_case.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

// Steps between two guard checks: a scan of the host arrays is cheap next to a step, so
// every 10 steps costs little, and it stops a blow-up before the runaway grains,
// clamped to the rim of the cell grid, make the neighbour search quadratic.
inline constexpr int64_t guard_interval = 10;

// A speed above this multiple of the free-fall speed from the top of the bin,
// sqrt(2 g H), means the integration has failed (no grain can gain it by falling).
inline constexpr double blowup_speed_factor = 20.0;

// Throws NumericalFailure (hopper_run.hpp) naming the first host (by its id) whose
// pose or velocity is not finite, whose speed exceeds the bound, or (siphpm) one of whose
// sub-spheres is not finite or farther from its anchor than its own diameter, with the
// likely causes for this case and what to change. Under siphpm `perturbed` lists the
// sub-spheres with an offset of their own (Stepper::free), the only ones whose own state
// can go wrong; empty under rigid.
void check_state(const World& w, const PerturbedSubSpheres& perturbed, int64_t step, const ResolvedCase& c);

}  // namespace sipdem
