#pragma once
// One time step as a sequence of named stages over the arrays:
//   kick hosts (dt/2) -> drift hosts (dt) -> move sub-spheres (siphpm: eq. 4, 7 about
//   their anchors; rigid: nothing, see below) -> broad phase (rebuild if needed) ->
//   contact forces (eq. 1-3) -> gather onto sub-spheres and hosts (eq. 2, 5-6) ->
//   kick hosts (dt/2).
// The model is chosen once per step, never per contact. Under the spheropolygon
// representation the contact stage is spheropolygon_forces.hpp over host pairs (each host
// one proxy sub-sphere, slaved as under `rigid`), with the cores placed once per step.
//
// A step writes no sub-sphere positions or velocities (w.subs.x, y, vx, vy): the contact
// stage computes the ones it needs, under `rigid` from their host's pose, under siphpm
// from their host's free frame (free_motion.hpp) and, for the few perturbed ones, the
// placement offsets the update stores. All are brought up to date at a neighbour-list
// rebuild and by sync_subspheres, so a step streams no per-sub-sphere arrays it does
// not need.
#include "sipdem/integrate/siphpm.hpp"
#include "sipdem/neighbor/neighbor_list.hpp"
#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/physics/spheropolygon_forces.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

enum class Model { rigid, siphpm };

// How a host's border meets others: its sub-sphere cover (the paper's model, `model` says
// how the sub-spheres move) or its spheropolygon (the reference; `model` is rigid).
enum class Representation { subspheres, spheropolygon };

struct Stepper {
  Model model = Model::rigid;
  Representation representation = Representation::subspheres;
  double dt = 1e-5;          // s
  double drag = 0.0;         // N s/m on every host, used while filling
  ContactModel contact;
  SiphpmParams siphpm;       // used when model == siphpm
  NeighborSettings neighbor;
  NeighborList list;
  NeighborList spare;        // the previous list, whose storage the next build reuses
  HostRotations rotations;   // of the host angles after the step's drift
  PairForces pair_forces;
  WorldCores cores;          // spheropolygon: the cores at the step's poses (derived, not saved)
  RestoringReaction reaction;  // siphpm with restoring_reaction: R of the step per host
  FreeMotion free;           // siphpm: the free frames and the perturbed sub-spheres (derived, not saved)
  RestoringPropagators propagators;  // siphpm: each shape's restoring propagators over dt (derived, not saved)
  ContactStats contacts;     // touching pairs and largest overlap at the last contact stage
  double max_deviation = 0.0;  // largest |dzeta| after the last step (siphpm), m
  double staleness = 0.0;      // list_staleness at the end of the last step (derived, not saved)
};

// Places sub-spheres, builds the neighbour list and computes the forces of the initial
// state, so the first step's opening kick uses them.
void prepare(World& w, Stepper& s);

// Advances the world by one step of s.dt.
void step(World& w, Stepper& s);

// Brings the stored sub-sphere positions and velocities up to date with the hosts (and
// the deviations, siphpm). Call it before reading w.subs.x, y, vx, vy.
void sync_subspheres(World& w, const Stepper& s);

// Forces a neighbour-list rebuild now (after walls change); `sub_map` after removals.
void rebuild_neighbors(World& w, Stepper& s, const std::vector<int32_t>* sub_map = nullptr);

}  // namespace sipdem
