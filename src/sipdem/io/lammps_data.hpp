#pragma once
// Export of a rigid-model world to LAMMPS, for the side-by-side peer benchmark in
// bench/peers/lammps/: the sub-discs as `atom_style sphere` atoms with a molecule id per
// host (read through `fix property/atom mol`), the hosts' exact mass, centroid, inertia
// and momenta as a `fix rigid/small ... infile` file, and the contact, drag and wall
// parameters as LAMMPS input lines to `include`.
//
// Sub-disc positions and velocities are read from the sub-sphere arrays, which must be
// up to date with the hosts (sync_subspheres; a rebuild or `prepare` does it).
#include <cstdint>
#include <filesystem>
#include <string>

#include "sipdem/integrate/stepper.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

struct LammpsFiles {
  std::filesystem::path data;    // read_data file: box, Atoms, Velocities, Molecules
  std::filesystem::path bodies;  // fix rigid/small infile: mass, centroid, inertia, momenta per host
  std::filesystem::path params;  // `variable` lines: dt, stiffness, damping, friction, gravity, drag, skin
  std::filesystem::path walls;   // the active walls as fix wall/gran commands
};

// Writes the four files next to `data` (data, data.bodies, data.params, data.walls).
// The walls become infinite planes, which reproduce the segments only while no wall is
// switched off (the closed hopper: with the plug removed, the inclined planes extended
// below the orifice would close it again), so an inactive wall is refused. Throws
// std::runtime_error on a refused state or a failed write.
LammpsFiles write_lammps_case(const std::filesystem::path& data, const World& w, const Stepper& s);

// Figures both codes can print after the same run, to show they did the same work.
struct LammpsCheck {
  int64_t contacts = 0;        // touching sub-sphere pairs of different hosts
  int64_t wall_contacts = 0;   // touching sub-sphere-wall pairs
  double ke_translational = 0.0;  // sum 1/2 M V^2, J
  double ke_rotational = 0.0;     // sum 1/2 I Omega^2, J
  double mean_y = 0.0;            // mean host centroid height, m
};
// `contacts`: the counts of the last contact stage (Stepper::contacts).
LammpsCheck lammps_check(const World& w, const ContactStats& contacts);

// `sipdem bench --lammps-data FILE`: builds the default case as `bench --case rigid:2000:1`
// does (rigid, `warmup` filling steps), writes the LAMMPS files, then takes the same
// `steps` plain steps as the timed benchmark (untimed here) and writes FILE.check.json
// with the figures of lammps_check at the start and, averaged like the benchmark's
// contacts_per_step, over the run, and at its end. Prints where it wrote the files.
// Returns the process exit code.
int lammps_bench_export(const std::string& data, int warmup, int steps);

}  // namespace sipdem
