// The calibration probe (scenario/probe.hpp) against closed forms of the linear
// spring-dashpot with no tension (restitution.hpp), on the paper's grain (the default
// case: A = 6.5 mm^2, d_s = 0.36 mm, rigid, e = 0.5, mu = 0.5).
//  - One contact realises the configured e: a circle dropped on a wall (one disc), a
//    hexagon dropped on a vertex (one sub-sphere pair).
//  - A face dropped flat engages the n sub-spheres of the face in parallel, each with the
//    dashpot of the host's mass: stiffness n k, dashpot n eta, so the damping ratio of the
//    host is sqrt(n) zeta and the face rebounds with e(sqrt(n) zeta) < e.
//  - A square resting face-on on a fixed square is held by its sub-spheres nested in the
//    grooves of the other face beyond atan(mu): it tips before it slides.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <unistd.h>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sipdem/physics/restitution.hpp"
#include "sipdem/io/case_file.hpp"
#include "sipdem/scenario/probe.hpp"

namespace sipdem {
namespace {

constexpr double pi = std::numbers::pi;

ResolvedCase case_of(int sides, double restitution = 0.5) {
  HopperCase d;
  d.particles.shape = sides == 0 ? ShapeKind::circle : ShapeKind::polygon;
  d.particles.sides = sides == 0 ? 6 : sides;
  d.contact.restitution = restitution;
  return resolve(d);
}

TEST(ProbeDrop, CircleOnWallRealisesTheSetRestitution) {
  // One disc, m_eff = M: the configured e, resolved in 300+ steps a contact.
  for (const double e : {0.1, 0.5, 0.9}) {
    HopperCase d;
    d.particles.shape = ShapeKind::circle;
    d.contact.restitution = e;
    d.simulation.dt = 1e-6;
    const DropResult r = drop_test(resolve(d), 0.0, ProbeTarget::wall);
    EXPECT_EQ(r.max_pairs, 1);
    EXPECT_NEAR(r.restitution, e, 0.02 * e) << "e = " << e;
    EXPECT_NEAR(r.spin_after, 0.0, 1e-9);
  }
  // And at the auto dt (40-80 steps a contact). The overdamped dashpot of e = 0.1
  // (zeta > 1), read at half-step velocities, rebounds lower there (docs/probe.md).
  for (const double e : {0.5, 0.9}) {
    const DropResult r = drop_test(case_of(0, e), 0.0, ProbeTarget::wall);
    EXPECT_NEAR(r.restitution, e, 0.02 * e) << "e = " << e << " at the auto dt";
  }
}

TEST(ProbeDrop, HexagonCornerOnWallRealisesTheSetRestitution) {
  const DropResult r = drop_test(case_of(6), pi / 6.0, ProbeTarget::wall);
  EXPECT_EQ(r.max_pairs, 1);  // the vertex sub-sphere alone
  EXPECT_NEAR(r.restitution, 0.5, 0.05 * 0.5);
}

TEST(ProbeDrop, FaceOnWallRealisesTheSqrtNDampingRatio) {
  // The closed form is the no-tension e(zeta) of restitution.hpp at zeta' = sqrt(n) zeta:
  // the textbook exp(-pi z / sqrt(1 - z^2)) assumes a dashpot that may pull and gives
  // 0.08 for the hexagon's zeta' = 0.63, where the law stops at zero force.
  // At dt = 1 us a face contact lasts 150 steps: the continuum law, not its stepping, is
  // compared (at the auto dt, 18 steps, the phase mean lies 5-7 % lower; docs/probe.md).
  for (const int sides : {4, 6}) {
    HopperCase d;
    d.particles.sides = sides;
    d.simulation.dt = 1e-6;
    const ResolvedCase c = resolve(d);
    const int n = c.decoration.per_side;
    const DropResult r = drop_test(c, 0.0, ProbeTarget::wall);
    EXPECT_EQ(r.max_pairs, n) << sides;
    const double expected = restitution_for_damping_ratio(std::sqrt(n) * c.zeta);
    EXPECT_LT(r.restitution, 0.8 * 0.5) << sides;
    EXPECT_NEAR(r.restitution, expected, 0.05 * expected) << sides << "-gon, n = " << n;
    EXPECT_NEAR(r.spin_after, 0.0, 1e-6) << sides;  // symmetric: no spin
  }
}

// The default case with per_host_pair damping, at its own auto dt, rigid and siphpm:
// every drop of the probe, face or corner, on a wall or on a copy, within 5 % of the set e.
TEST(ProbeDrop, HostPairDampingRealisesTheSetRestitutionAtTheAutoDt) {
  for (const Model model : {Model::rigid, Model::siphpm})
    for (const int sides : {3, 6}) {
      HopperCase d;
      d.particles.sides = sides;
      d.subspheres.model = model;
      d.contact.damping = Damping::per_host_pair;
      const ResolvedCase c = resolve(d);
      for (const ProbeTarget target : {ProbeTarget::wall, ProbeTarget::copy})
        for (const double angle : {0.0, pi / sides}) {
          const DropResult r = drop_test(c, angle, target);
          EXPECT_NEAR(r.restitution, 0.5, 0.05 * 0.5)
              << to_string(model) << ", " << sides << "-gon, " << (angle == 0.0 ? "face" : "corner")
              << (target == ProbeTarget::wall ? " on a wall" : " on a copy");
        }
    }
}

TEST(ProbeDrop, CornerOnCopyRealisesTheSetRestitution) {
  // A square's face has a sub-sphere at its middle (9 per side): the vertex lands on it,
  // on the line of centres, one pair with m_eff = M/2. (A hexagon's 6 per side leave a
  // groove there: two pairs, inclined.)
  const DropResult r = drop_test(case_of(4), pi / 4.0, ProbeTarget::copy);
  EXPECT_EQ(r.max_pairs, 1);
  EXPECT_NEAR(r.restitution, 0.5, 0.05 * 0.5);
}

TEST(ProbeOnset, SquareOnFixedSquareTipsBeforeItSlides) {
  const ResolvedCase c = case_of(4);
  // At twice the probe's rate, to keep the test short: the detected tilt then lies
  // 0.16 deg later (docs/probe.md), well inside the bounds below.
  const OnsetResult r = tilt_onset(c, ProbeTarget::copy, 2.0 * probe_tilt_rate);
  EXPECT_EQ(r.mode, OnsetMode::tip);
  // Far beyond atan(mu) = 26.6 deg: the nested sub-spheres interlock, so it never slides.
  EXPECT_GT(r.angle_deg, std::atan(c.def.contact.friction) * 180.0 / pi + 5.0);
  // And below the tilt that would tip it about a pivot that holds, the contact of the
  // downhill-most pair: the particle sits l/2 downhill, its centre line
  // sqrt(d_s^2 - (l/2)^2) above the copy's; that pair's contact lies at x = s/2 + l/4.
  const double a = c.props.inradius, half_side = 0.5 * c.props.side, ds = c.def.subspheres.diameter;
  const double l = c.props.side / (c.decoration.per_side - 1);
  const double rise = std::sqrt(ds * ds - 0.25 * l * l);
  const double pivot_deg = std::atan((half_side - 0.25 * l) / (a + 0.5 * rise)) * 180.0 / pi;
  EXPECT_LT(r.angle_deg, pivot_deg);
}

// A cover converges to the spheropolygon of its rounding: under equal_area the centres
// lie on the core of the spheropolygon of rounding d_s / 2 and area A, and as the spacing
// s goes to zero the grooves between neighbours vanish. A square face-on on a fixed square
// slides once the tilt lifts its nested sub-spheres over the bumps, at atan(mu) plus the
// groove angle asin(s / 2 d_s), towards the spheropolygon's atan(mu), monotonically
// (coarser covers, s >= 0.5 d_s, tip over first: ProbeOnset). With per_host_pair damping
// the face rebounds with the spheropolygon's restitution at every spacing. (The face's
// stiffness n k_c does not converge: it grows as 1 / s, so the drops run at a dt that
// resolves the finest face in about 200 steps.)
TEST(ProbeConvergence, FinerCoversApproachTheSpheropolygon) {
  const auto square = [](double spacing, Representation rep, std::optional<double> dt = std::nullopt) {
    HopperCase d;
    d.simulation.dt = dt;
    d.particles.sides = 4;
    d.particles.representation = rep;
    d.subspheres.placement = Placement::equal_area;
    d.subspheres.spacing = spacing;
    d.contact.damping = Damping::per_host_pair;
    return resolve(d);
  };
  // At four times the probe's rate the detected onset lags the quasi-static one by under
  // 1 deg (docs/probe.md), the tolerance below.
  const double rate = 4.0 * probe_tilt_rate, lag = 1.0;
  const double friction_angle = std::atan(0.5) * 180.0 / pi;
  const ResolvedCase sphero = square(1.0, Representation::spheropolygon);
  const OnsetResult onset_ref = tilt_onset(sphero, ProbeTarget::copy, rate);
  EXPECT_EQ(onset_ref.mode, OnsetMode::slide);
  EXPECT_NEAR(onset_ref.angle_deg, friction_angle + 0.5 * lag, 0.5 * lag);
  const double drop_dt = 2e-7;  // s
  const double e_ref = drop_test(square(1.0, Representation::spheropolygon, drop_dt), 0.0, ProbeTarget::wall).restitution;
  for (const double spacing : {1.0, 0.5, 0.25, 0.125}) {
    const double e =
        drop_test(square(spacing, Representation::subspheres, drop_dt), 0.0, ProbeTarget::wall).restitution;
    std::printf("  spacing %.3f d_s: face e %.4f; spheropolygon %.4f\n", spacing, e, e_ref);
    EXPECT_NEAR(e, e_ref, 0.01 * e_ref) << "spacing " << spacing;
  }
  double onset_gap = INFINITY;
  for (const double spacing : {0.25, 0.125}) {
    const ResolvedCase c = square(spacing, Representation::subspheres);
    const OnsetResult onset = tilt_onset(c, ProbeTarget::copy, rate);
    const double groove_deg = c.cover.groove_angle * 180.0 / pi;
    std::printf("  spacing %.3f d_s: onset %.2f deg (%s), atan(mu) + groove %.2f deg; spheropolygon %.2f deg\n",
                spacing, onset.angle_deg, to_string(onset.mode).c_str(), friction_angle + groove_deg,
                onset_ref.angle_deg);
    EXPECT_EQ(onset.mode, OnsetMode::slide) << "spacing " << spacing;
    EXPECT_NEAR(onset.angle_deg, friction_angle + groove_deg + 0.5 * lag, 0.5 * lag) << "spacing " << spacing;
    EXPECT_LT(onset.angle_deg - onset_ref.angle_deg, onset_gap) << "spacing " << spacing;
    onset_gap = onset.angle_deg - onset_ref.angle_deg;
  }
}

// The command, through the program: a circle probes fast (one disc rolls at once).
struct Outcome {
  int status = -1;
  std::string out, err;
};

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Outcome run_probe_command(const std::string& args, const std::string& example = "hopper_hexagon.toml") {
  const auto dir = std::filesystem::temp_directory_path() / ("sipdem_probe_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cmd = "timeout 120 '" + std::string(SIPDEM_BINARY) + "' probe '" + SIPDEM_EXAMPLES_DIR + "/" +
                          example + "' " + args + " >'" + (dir / "out").string() + "' 2>'" +
                          (dir / "err").string() + "'";
  const int raw = std::system(cmd.c_str());
  Outcome o;
  if (raw != -1 && WIFEXITED(raw)) o.status = WEXITSTATUS(raw);
  o.out = read_text(dir / "out");
  o.err = read_text(dir / "err");
  std::filesystem::remove_all(dir);
  return o;
}

TEST(ProbeCommand, JsonHasEveryField) {
  const Outcome o = run_probe_command("--set particles.shape=\"circle\"");
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  for (const char* k : {"face_restitution", "corner_restitution", "face_restitution_on_copy",
                        "corner_restitution_on_copy", "face_on_face_onset_deg", "onset_mode",
                        "face_on_wall_onset_deg", "face_on_wall_onset_mode", "envelope_area",
                        "envelope_equivalent_diameter", "settings"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"shape", "model", "restitution", "friction", "wall_friction", "dt"})
    EXPECT_TRUE(j["settings"].contains(k)) << k;
  EXPECT_EQ(j["settings"]["shape"], "circle");
  EXPECT_EQ(j["onset_mode"], "roll");
  EXPECT_NEAR(j["face_restitution"].get<double>(), 0.5, 0.01);
}

// A mixture probes each species' own particle with the mixture's k_c and dt: dropped on a
// wall, a disc of the bidisperse case (one disc contact, m_eff = M = rho A t of its own
// species) stays in contact for a time proportional to sqrt(M / k_c) at the one damping
// ratio (restitution.hpp), so the large disc of 1.96 times the area for 1.4 times as
// long; within 1 %.
TEST(ProbeMixture, EachSpeciesDropsWithItsOwnMass) {
  const LoadedCase lc = load_case(std::string(SIPDEM_EXAMPLES_DIR) + "/hopper_bidisperse.toml", {});
  ASSERT_TRUE(lc.ok());
  const ResolvedCase& c = lc.resolved;
  ASSERT_EQ(c.species.size(), 2u);
  std::vector<double> contact, masses;
  for (size_t k = 0; k < 2; ++k) {
    const ResolvedCase v = species_view(c, k);
    const ParticlesDef& p = c.species[k].particles;
    const double mass = p.density * p.area * c.def.particles.thickness;
    EXPECT_NEAR(v.mass, mass, 1e-12 * mass) << c.species[k].name;
    EXPECT_EQ(v.k_c, c.k_c);
    EXPECT_EQ(v.dt, c.dt);
    const DropResult r = drop_test(v, 0.0, ProbeTarget::wall);
    EXPECT_EQ(r.max_pairs, 1) << c.species[k].name;
    EXPECT_NEAR(r.restitution, c.def.contact.restitution, 0.02 * c.def.contact.restitution) << c.species[k].name;
    contact.push_back(r.contact_time);
    masses.push_back(mass);
  }
  const double ratio = std::sqrt(masses[1] / masses[0]);
  EXPECT_NEAR(contact[1] / contact[0], ratio, 0.01 * ratio);
}

// The command on a mixture: one named row per species, each with its own particle.
TEST(ProbeCommand, MixtureHasARowPerSpecies) {
  const Outcome o = run_probe_command("", "hopper_bidisperse.toml");
  ASSERT_EQ(o.status, 0) << o.err;
  const nlohmann::json j = nlohmann::json::parse(o.out);
  ASSERT_EQ(j["species"].size(), 2u);
  EXPECT_EQ(j["species"][0]["species"], "small");
  EXPECT_EQ(j["species"][1]["species"], "large");
  EXPECT_EQ(j["species"][0]["settings"]["area"].get<double>(), 4.3919e-6);
  EXPECT_EQ(j["species"][1]["settings"]["area"].get<double>(), 8.6081e-6);
  EXPECT_EQ(j["species"][1]["onset_mode"], "roll");
  const Outcome t = run_probe_command("--table", "hopper_bidisperse.toml");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("species small:"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("species large:"), std::string::npos) << t.out;
}

TEST(ProbeCommand, BadInputExitsTwoWithNothingOnStdout) {
  const Outcome o = run_probe_command("--set contact.friction=-1");
  EXPECT_EQ(o.status, 2);
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_NE(o.err.find("contact.friction"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace sipdem
