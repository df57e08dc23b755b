#pragma once
// The hopper case as plain definitions with defaults (the case-file sections of
// docs/case-file.md), and its resolution into the numbers a run uses: mass properties,
// "auto" stiffness and time step, with the reason for each.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sipdem/geometry/cover.hpp"
#include "sipdem/geometry/decoration.hpp"
#include "sipdem/geometry/polygon.hpp"
#include "sipdem/integrate/stepper.hpp"
#include "sipdem/integrate/time_step.hpp"
#include "sipdem/world/world.hpp"

namespace sipdem {

struct SimulationDef {
  uint64_t seed = 1;
  std::optional<double> dt;   // s; empty = "auto"
  double end_time = 20.0;     // s of simulated time since the start of filling
  int threads = 0;            // 0: one thread or all cores, chosen by timing (thread_choice.hpp)
  std::optional<double> skin; // m: the neighbour list's margin beyond touching; empty = "auto"
};

// particles.shape: a regular polygon of `sides`, a circle, a rectangle of `aspect_ratio`,
// or any simple polygon given by its vertices.
enum class ShapeKind { polygon, circle, rectangle, vertices };

struct ParticlesDef {
  ShapeKind shape = ShapeKind::polygon;
  int sides = 6;              // polygon sides, 3..64
  double aspect_ratio = 2.0;  // rectangle: long side / short side, >= 1
  std::vector<Vec2> vertices; // vertices: the outline as given (any position, scale and orientation), m or any unit
  std::string vertices_file;  // where the vertices came from ("" = particles.vertices in the case file)
  std::vector<int> vertex_lines;  // the line of each vertex in its file
  double area = 6.5e-6;       // m^2, every particle (the paper's A_p)
  int count = 2000;
  double density = 2500.0;    // kg/m^3
  double thickness = 2.877e-3;  // m, out of plane: M = rho A t
  Representation representation = Representation::subspheres;
  std::optional<double> rounding;  // spheropolygon rounding, m; empty = d_s / 2 (ignored for circles)
};

// [[species]] size_distribution: every particle of the species' `area`, or equivalent
// diameters drawn uniform or lognormal with the mean of `area`'s d_eq and relative standard
// deviation `spread` (docs/case-file.md); each particle's area is then pi d^2 / 4.
enum class SizeDistribution { none, uniform, lognormal };

// One kind of particle of a mixture ([[species]]): its shape and material (the shape keys,
// area and density of `particles`; count, thickness and representation are the case's),
// its friction, and its share of particles.count, by `fraction` or as a `count`.
struct SpeciesDef {
  std::string name;
  ParticlesDef particles;
  double friction = 0.5;            // mu against every particle of this species
  std::optional<double> fraction;   // by number; empty: `count`
  int count = 0;
  SizeDistribution size_distribution = SizeDistribution::none;
  double spread = 0.0;              // relative standard deviation of d_eq
};

struct SubspheresDef {
  Model model = Model::rigid;
  double diameter = 3.6e-4;   // d_s, m (d_eq / 8)
  Placement placement = Placement::on_border;
  CircleCover circle = CircleCover::disc;  // a circle's cover: one disc of d_eq, or a ring of d_s sub-spheres
  double spacing = 1.0;       // largest centre spacing of neighbouring sub-spheres, in d_s, (0, 1]
  // siphpm only:
  double mass_fraction = 0.05;  // m_p = mass_fraction * M / N_s: the skin weighs this fraction of the host
  std::optional<double> restoring_stiffness;  // k_r, N/m; empty = "auto" (10 k_c)
  std::optional<double> restoring_damping;    // eta_r, N s/m; empty = "auto" (critical)
  bool restoring_reaction = false;            // the host receives -R (conservative variant)
  RestoringIntegrator restoring_integrator = RestoringIntegrator::exact;
};

struct ContactDef {
  std::optional<double> stiffness;  // k_c, N/m; empty = "auto"
  double restitution = 0.5;         // e, (0, 1]
  double friction = 0.5;            // mu particle-particle
  double wall_friction = 0.5;       // mu particle-wall
  Damping damping = Damping::per_subsphere_pair;  // dashpots of sub-sphere pairs touching in parallel
};

struct HopperDef {
  double width = 0.2;         // W, m
  double height = 0.65;       // H, m, from the orifice plane to the top of the bin
  double base_angle = 70.0;   // alpha, degrees from the horizontal, [0, 90): 0 is a flat-bottomed silo
  double orifice = 0.025;     // D_o, m
  double clog_time = 2.0;     // s without an exit (while particles remain) that means a clog
  bool refill = false;        // every particle that leaves is put back on top of the bed
};

// A fixed body centred above the orifice (x = 0) at `height` over the orifice plane: a
// disc of `diameter` or a horizontal segment of `length`.
enum class ObstacleShape { none, disc, segment };
struct ObstacleDef {
  ObstacleShape shape = ObstacleShape::none;
  double diameter = 0.0;      // m (disc)
  double length = 0.0;        // m (segment)
  double height = 0.0;        // m, of its centre above the orifice plane
};

// The clogging protocol (docs/model.md): a clog is no exit for `detect_time` (or a bed at
// rest, kinetic_energy_threshold); it is broken
// by an upward blow on the grains near the orifice or by a vertical shaking of the silo,
// or ends the run (none). The run stops after `avalanches` avalanches (0: at end_time).
enum class Unclog { none, blow, vibrate };
struct CloggingDef {
  Unclog unclog = Unclog::none;
  std::optional<double> detect_time;  // s; empty = hopper.clog_time
  int avalanches = 0;
  double blow_acceleration = 100.0;   // m/s^2, upward, on the grains within D_o of the orifice centre
  double blow_duration = 0.02;        // s
  double vibrate_amplitude = 0.001;   // m, of the walls' displacement A (1 - cos 2 pi f t)
  double vibrate_frequency = 30.0;    // Hz
  double vibrate_duration = 0.1;      // s, rounded up to whole periods
  // eps: a clog is also a bed whose kinetic energy is below eps M g d_eq (0: off)
  double kinetic_energy_threshold = 0.0;
};

// The outlet profile (measure/outlet_profile.hpp): bins across the orifice and the
// height of the band centred on the orifice plane.
struct OutletDef {
  int bins = 12;       // equal bins across |x| < D_o / 2
  double band = 1.0;   // band height in units of d_eq, (0, 5]
};

// How snapshots fill the particles: by initial height layer (the paper's banded
// discharge pictures) or by speed.
enum class Colouring { layer, speed, species };

struct OutputDef {
  std::string dir = "out/hopper";
  double series_interval = 0.01;  // s between series.csv rows
  double frame_interval = 0.1;    // s between frames (0 = none)
  double checkpoint_interval = 1.0;         // s of simulated time between checkpoints (0 = none)
  double checkpoint_wall_interval = 600.0;  // s of wall-clock time between checkpoints (0 = none)
  Colouring colour = Colouring::layer;  // snapshots/*.png
};

struct HopperCase {
  SimulationDef simulation;
  ParticlesDef particles;
  std::vector<SpeciesDef> species;  // [[species]]; empty: the one species of `particles`
  SubspheresDef subspheres;
  ContactDef contact;
  HopperDef hopper;
  ObstacleDef obstacle;
  CloggingDef clogging;
  OutletDef outlet;
  OutputDef output;
};

struct ResolvedCase {
  HopperCase def;
  // The species (case_species) with their counts, the World's shape table (one shape per
  // species, or per particle of a species with a size distribution; HostShape::species
  // says whose) and the shape of each poured particle in pour order.
  std::vector<SpeciesDef> species;
  std::vector<HostShape> shapes;
  std::vector<int32_t> charge;
  // The extremes over every shape, for what one number must cover: the pour lattice and
  // exit line (largest), the filling drag (heaviest).
  double largest_reach = 0.0;              // m
  double largest_equivalent_diameter = 0.0;  // m
  double heaviest_mass = 0.0;              // kg
  // Below: the first species' particle at its nominal area (the only one without [[species]]).
  ShapeDef shape;
  ShapeProperties props;
  Decoration decoration;   // under spheropolygon: the one proxy sub-sphere (world.hpp)
  CoverGeometry cover;     // envelope, union area, spacing and groove of the cover (a spheropolygon: area A, no groove)
  Spheropolygon spheropolygon;  // core and rounding (spheropolygon only; empty otherwise)
  double gravity = standard_gravity;  // |g|, m/s^2, pointing down (-y)
  double mass = 0.0;       // M, kg
  double inertia = 0.0;    // I, kg m^2
  double bed_height = 0.0; // estimated settled bed height, m
  int capacity = 0;        // particles the pour lattice can place in the bin
  double k_c = 0.0;
  std::string k_c_reason;
  double zeta = 0.0;       // particle-particle damping ratio from e
  double zeta_wall = 0.0;  // particle-wall damping ratio from e
  SiphpmParams siphpm;     // m_p, k_r, eta_r of each shape as resolved (siphpm)
  std::vector<RestoringSpring> species_springs;  // of each species' particle at its nominal area (siphpm)
  std::string k_r_reason, eta_r_reason;
  TimeStepLimits limits;
  double dt = 0.0;
  std::string dt_reason;
  double skin = 0.0;       // m: the neighbour list's skin, simulation.skin or its auto rule
  std::string skin_reason;
  std::string case_text;   // the case as loaded, overrides applied (a run's case.toml); "" if not from a file
};

// The case as the particle of species k at its nominal area (a size distribution's mean
// d_eq) sees it, for sipdem probe: that particle in place of the first species' (shape,
// cover, mass, friction and, under siphpm, restoring spring) as the one shape, with the
// case's k_c, damping and dt.
ResolvedCase species_view(const ResolvedCase& c, size_t k);

// The sub-spheres of one host shape under siphpm: m_p = mass_fraction M / N_s of that
// shape, k_r as set or auto_restoring_stiffness_factor k_c, eta_r as set or the critical
// 2 sqrt(k_r m_p) of that m_p.
RestoringSpring restoring_spring(const SubspheresDef& sd, double k_c, const HostShape& s);

// "auto" restoring spring: k_r = this multiple of k_c. In the quasi-static limit the skin
// acts as springs in series, 1/k_eff = 1/k_c + 2/k_r, so 10 k_c keeps 83 % of k_c.
inline constexpr double auto_restoring_stiffness_factor = 10.0;

// Packing fraction assumed for the settled bed when estimating its height (2D random
// packings of frictional discs and polygons lie at 0.76-0.82).
inline constexpr double assumed_solid_fraction = 0.8;

// The shape of the case's particles: the regular polygon or circle {sides, area}, or the
// rectangle's or vertices' outline scaled to the area and centred on its centroid.
ShapeDef case_shape(const ParticlesDef& p);
// Its name in words: "circle", "6-gon", "3:1 rectangle", "12-vertex outline".
std::string shape_name(const ParticlesDef& p);
std::string to_string(ShapeKind k);

// The case's species: its [[species]], or the one species of [particles] with
// contact.friction. Counts as given, or from the fractions by the largest remainder:
// floor(fraction N) each, then one more to the species of the largest remainders (the
// first listed of equal ones) until they sum to particles.count.
std::vector<SpeciesDef> case_species(const HopperCase& c);
// More than one species: the mixture outputs and the per-pair friction are on.
bool is_mixture(const HopperCase& c);
std::string to_string(SizeDistribution d);

// The equivalent diameters of `count` particles of a species, drawn from its own stream
// of the seed (docs/case-file.md); all d_eq of `area` without a size distribution.
std::vector<double> species_diameters(const SpeciesDef& s, uint64_t seed, int index);

// Pair friction of two species: the geometric mean sqrt(mu_a mu_b), as Box2D's
// b2MixFriction and LAMMPS's pair granular mix their friction coefficients.
double mixed_friction(double mu_a, double mu_b);

// Salts of the seed for the species' size draws and for the mixing of the charge.
inline constexpr uint64_t size_stream = 0x73697a6573ULL;
inline constexpr uint64_t mix_stream = 0x6d6978ULL;

// Computes every derived quantity; assumes the definition passed validation.
ResolvedCase resolve(const HopperCase& c);

// The stepper settings a case selects, the same for every scene built on it (the hopper,
// the probe's benches): model, dt, contact law, siphpm parameters and neighbour skin. The
// scene sets its own neighbour box and drag.
Stepper case_stepper(const ResolvedCase& c);

// The spheropolygon rounding of the case: particles.rounding, or d_s / 2.
double case_rounding(const HopperCase& c);

// The model the sub-spheres follow: the case's, and `rigid` for the spheropolygon's proxies.
Model case_model(const HopperCase& c);

// The overlap budget of "auto" stiffness: the weight of the full bed column above one
// particle (hydrostatic, phi rho g h over the particle's width d_eq and thickness t),
// shared by the two contacts it rests on, compresses each by at most this fraction of d_s.
inline constexpr double auto_stiffness_overlap = 0.01;
// ... and, for shallow beds where impacts rather than weight set the overlap, no less than
// the stiffness with which one sub-sphere pair stops a host arriving at sqrt(g d_eq)
// (m_eff = M/2) within this fraction of d_s.
inline constexpr double auto_stiffness_impact_overlap = 0.05;

std::string to_string(Model m);
std::string to_string(Representation r);
std::string to_string(RestoringIntegrator i);
std::string to_string(ObstacleShape s);
std::string to_string(Unclog u);
std::string to_string(Colouring c);
// The colouring of a name to_string gives ("layer" for any other).
Colouring colouring_named(const std::string& name);

// The time without an exit that means a clog: clogging.detect_time, or hopper.clog_time.
double clog_detect_time(const HopperCase& c);

}  // namespace sipdem
