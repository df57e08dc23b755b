#include "sipdem/io/lammps_data.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "sipdem/physics/contact_forces.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

namespace {

std::filesystem::path with_suffix(const std::filesystem::path& p, const std::string& suffix) {
  return std::filesystem::path(p.string() + suffix);
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", p.string()));
}

// LAMMPS gran styles take one damping rate gamma (1/s) per pair style and multiply it by
// the effective mass of the contact, where a rigid-body atom counts with its body's mass.
// One rate reproduces sipdem's eta = 2 zeta sqrt(k m_eff) only if every host has the
// same mass, which the hopper cases satisfy (one shape); anything else is refused.
double common_host_mass(const Hosts& h) {
  const double m = h.mass.front();
  for (double mi : h.mass)
    if (std::abs(mi - m) > 1e-12 * m)
      throw std::runtime_error(
          "LAMMPS export: hosts of different masses need per-pair damping, which gran styles lack");
  return m;
}

int32_t common_subsphere_count(const Hosts& h) {
  const int32_t n = h.sub_count.front();
  for (int32_t ni : h.sub_count)
    if (ni != n)
      throw std::runtime_error("LAMMPS export: the per-atom drag assumes the same sub-sphere count per host");
  return n;
}

std::string walls_text(const World& w) {
  std::string t =
      "# The hopper walls as granular walls, written by `sipdem bench --lammps-data`. Each segment is\n"
      "# an infinite plane on the side where the bodies are; with every segment in place (plug\n"
      "# closed) the planes bound the same region as the segments.\n";
  const Hosts& h = w.hosts;
  for (size_t k = 0; k < w.walls.size(); ++k) {
    const Wall& wl = w.walls[k];
    if (!wl.active)
      throw std::runtime_error("LAMMPS export: a wall is switched off (orifice open); infinite planes would close it");
    const Vec2 d = wl.b - wl.a;
    Vec2 n = perp(d) * (1.0 / norm(d));
    // The side of the wall most host centroids are on is the inside.
    size_t positive = 0;
    for (size_t i = 0; i < h.size(); ++i) positive += dot(Vec2{h.x[i], h.y[i]} - wl.a, n) > 0.0;
    if (2 * positive < h.size()) n = n * -1.0;
    const std::string coeffs = fmt::format("hooke/history ${{kn}} ${{kt}} ${{gamma_wall}} ${{gamma_wall}} {} 1",
                                           wl.friction);
    // fix wall/gran of this LAMMPS version has no limit_damping keyword for the hooke
    // styles: its normal force may turn briefly attractive while a sub-disc leaves a wall,
    // where sipdem's is clamped at zero.
    // Axis-aligned walls use the plain plane walls (cheaper than a region), the others a
    // plane region whose normal points inside.
    if (std::abs(n.y) < 1e-12) {
      const std::string a = fmt::format("{:.17g}", wl.a.x);
      t += fmt::format("fix wall{} all wall/gran {} xplane {} {}\n", k, coeffs, n.x > 0 ? a : "NULL",
                       n.x > 0 ? "NULL" : a);
    } else if (std::abs(n.x) < 1e-12) {
      const std::string a = fmt::format("{:.17g}", wl.a.y);
      t += fmt::format("fix wall{} all wall/gran {} yplane {} {}\n", k, coeffs, n.y > 0 ? a : "NULL",
                       n.y > 0 ? "NULL" : a);
    } else {
      t += fmt::format("region wall{} plane {:.17g} {:.17g} 0 {:.17g} {:.17g} 0 side in units box\n", k, wl.a.x, wl.a.y,
                       n.x, n.y);
      t += fmt::format("fix wall{} all wall/gran/region {} region wall{}\n", k, coeffs, k);
    }
  }
  return t;
}

}  // namespace

LammpsFiles write_lammps_case(const std::filesystem::path& data, const World& w, const Stepper& s) {
  const Hosts& h = w.hosts;
  const SubSpheres& b = w.subs;
  if (h.size() == 0) throw std::runtime_error("LAMMPS export: the world has no hosts");
  const double mass = common_host_mass(h);
  const int32_t n_s = common_subsphere_count(h);
  LammpsFiles f{data, with_suffix(data, ".bodies"), with_suffix(data, ".params"), with_suffix(data, ".walls")};

  // Data file, in full double precision so LAMMPS starts from the state sipdem holds.
  // The z extent is arbitrary in 2D (the atoms sit at z = 0), but must hold 0.
  const double d_s = 2.0 * b.radius.front();
  std::string t = fmt::format("LAMMPS data file: sipdem rigid hopper, {} bodies of {} sub-discs, t = {:.9g} s\n\n",
                              h.size(), n_s, w.time);
  t += fmt::format("{} atoms\n1 atom types\n\n", b.size());
  t += fmt::format("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\n", s.neighbor.lo.x,
                   s.neighbor.hi.x, s.neighbor.lo.y, s.neighbor.hi.y, -d_s, d_s);
  // Columns of atom_style sphere: id type diameter density x y z. The density column is
  // a placeholder: the input sets every sub-disc's mass to M / N_s with `set`, which does
  // not depend on how this LAMMPS version turns a density into a mass in 2D.
  t += "Atoms # sphere\n\n";
  std::string vel = "Velocities\n\n", mol = "Molecules\n\n";
  for (size_t i = 0; i < h.size(); ++i) {
    const size_t m0 = static_cast<size_t>(h.sub_begin[i]), m1 = m0 + static_cast<size_t>(h.sub_count[i]);
    for (size_t m = m0; m < m1; ++m) {
      t += fmt::format("{} 1 {:.17g} 1 {:.17g} {:.17g} 0\n", m + 1, 2.0 * b.radius[m], b.x[m], b.y[m]);
      vel += fmt::format("{} {:.17g} {:.17g} 0 0 0 {:.17g}\n", m + 1, b.vx[m], b.vy[m], h.omega[i]);
      mol += fmt::format("{} {}\n", m + 1, i + 1);
    }
  }
  write_text(f.data, t + "\n" + vel + "\n" + mol);

  // Rigid bodies: the host's own mass, centroid and inertia replace what LAMMPS would sum
  // from the sub-discs (a ring of point masses on the border has about twice the polygon's
  // inertia). Regular polygons and discs have an isotropic in-plane second moment, so the
  // tensor about the centroid is diag(I/2, I/2, I) in any orientation. Columns: id mass
  // xcm ycm zcm ixx iyy izz ixy ixz iyz vxcm vycm vzcm lx ly lz ixcm iycm izcm.
  t = fmt::format("# sipdem hosts as fix rigid/small bodies (id = molecule id)\n{}\n", h.size());
  for (size_t i = 0; i < h.size(); ++i) {
    const double inertia = 1.0 / h.inv_inertia[i];
    t += fmt::format("{} {:.17g} {:.17g} {:.17g} 0 {:.17g} {:.17g} {:.17g} 0 0 0 {:.17g} {:.17g} 0 0 0 {:.17g} 0 0 0\n",
                     i + 1, h.mass[i], h.x[i], h.y[i], 0.5 * inertia, 0.5 * inertia, inertia, h.vx[i], h.vy[i],
                     inertia * h.omega[i]);
  }
  write_text(f.bodies, t);

  // Parameters. sipdem's dashpot is eta = 2 zeta sqrt(k m_eff) with m_eff of the hosts
  // (M/2 between two equal hosts, M against a wall); LAMMPS multiplies gamma by the same
  // effective mass taken from the rigid bodies, so gamma = eta / m_eff. sipdem uses the
  // same eta tangentially, hence gamma_t = gamma_n.
  const ContactModel& cm = s.contact;
  const double m_pair = 0.5 * mass;
  const double g = norm(w.gravity);
  t = "# Parameters of the sipdem state, written by `sipdem bench --lammps-data` (SI units).\n";
  t += fmt::format("variable dt equal {:.17g}\n", s.dt);
  t += fmt::format("variable kn equal {:.17g}\n", cm.k_n);
  t += fmt::format("variable kt equal {:.17g}\n", cm.k_t);
  t += fmt::format("variable gamma_pair equal {:.17g}\n", 2.0 * cm.zeta * std::sqrt(cm.k_n * m_pair) / m_pair);
  t += fmt::format("variable gamma_wall equal {:.17g}\n", 2.0 * cm.zeta_wall * std::sqrt(cm.k_n * mass) / mass);
  t += fmt::format("variable mu equal {:.17g}\n", cm.mu);
  t += fmt::format("variable gravity equal {:.17g}\n", g);
  t += fmt::format("variable gx equal {:.17g}\nvariable gy equal {:.17g}\n", w.gravity.x / g, w.gravity.y / g);
  t += fmt::format("variable body_mass equal {:.17g}\n", mass);
  t += fmt::format("variable sub_mass equal {:.17g}\n", mass / n_s);
  // sipdem's filling drag -c V on each host; -c/N_s v on each of its N_s sub-discs sums
  // to the same force because the sub-discs' offsets sum to zero.
  t += fmt::format("variable drag_host equal {:.17g}\n", s.drag);
  t += fmt::format("variable drag_atom equal {:.17g}\n", s.drag / n_s);
  // The torques differ: the atoms' drag gives -c <|s|^2> Omega, sipdem's -c (I/M) Omega.
  // Recorded as the ratio of the two (LAMMPS / sipdem), for the README's comparison.
  double s2 = 0.0;
  const size_t m0 = static_cast<size_t>(h.sub_begin.front());
  for (size_t m = m0; m < m0 + static_cast<size_t>(n_s); ++m) s2 += b.ox[m] * b.ox[m] + b.oy[m] * b.oy[m];
  t += fmt::format("variable drag_torque_ratio equal {:.6g}\n", s2 / n_s * mass * h.inv_inertia.front());
  t += fmt::format("variable skin equal {:.17g}\n", s.neighbor.skin);
  // fix rigid/small needs ghost atoms out to a body's extent; the hosts' bounding
  // radius, twice over plus the skin, covers any sub-disc of a body from any other.
  double reach = 0.0;
  for (double r : h.reach) reach = std::max(reach, r);
  t += fmt::format("variable comm_cutoff equal {:.17g}\n", 2.0 * reach + s.neighbor.skin);
  t += fmt::format("variable subsphere_diameter equal {:.17g}\n", d_s);
  t += fmt::format("variable bodies equal {}\nvariable subspheres equal {}\n", h.size(), b.size());
  write_text(f.params, t);
  write_text(f.walls, walls_text(w));
  return f;
}

LammpsCheck lammps_check(const World& w, const ContactStats& cs) {
  LammpsCheck c;
  c.contacts = cs.contacts;
  c.wall_contacts = cs.wall_contacts;
  const Hosts& h = w.hosts;
  for (size_t i = 0; i < h.size(); ++i) {
    c.ke_translational += 0.5 * h.mass[i] * (h.vx[i] * h.vx[i] + h.vy[i] * h.vy[i]);
    c.ke_rotational += 0.5 * h.omega[i] * h.omega[i] / h.inv_inertia[i];
    c.mean_y += h.y[i];
  }
  if (h.size() > 0) c.mean_y /= static_cast<double>(h.size());
  return c;
}

namespace {
nlohmann::json to_json(const LammpsCheck& c) {
  return {{"contacts", c.contacts},
          {"wall_contacts", c.wall_contacts},
          {"ke_translational", c.ke_translational},
          {"ke_rotational", c.ke_rotational},
          {"mean_y", c.mean_y}};
}
}  // namespace

int lammps_bench_export(const std::string& data, int warmup, int steps) {
  try {
    // Refuse a path that cannot be written before spending the warm-up on it.
    const std::filesystem::path dir = std::filesystem::path(data).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      throw std::runtime_error(fmt::format("{} is not a directory", dir.string()));
    // One thread: the export is not timed, and it shares the machine with the timed runs.
    omp_set_num_threads(1);
    HopperCase def;
    def.subspheres.model = Model::rigid;
    const ResolvedCase c = resolve(def);
    RunState st = start_run(c);
    advance_run(st, c, {}, warmup);
    World& w = st.world;
    Stepper& s = st.stepper;
    prepare(w, s);  // as the benchmark does before its timed steps; places the sub-spheres
    const LammpsFiles f = write_lammps_case(data, w, s);
    const LammpsCheck start = lammps_check(w, s.contacts);
    // The benchmark's timed loop, with its ten samples of the contact count.
    const int samples = 10;
    double contacts = 0.0, wall_contacts = 0.0;
    for (int k = 0; k < samples; ++k) {
      for (int n = 0; n < steps / samples; ++n) step(w, s);
      contacts += static_cast<double>(s.contacts.contacts);
      wall_contacts += static_cast<double>(s.contacts.wall_contacts);
    }
    const LammpsCheck end = lammps_check(w, s.contacts);
    const nlohmann::json j = {{"warmup", warmup},
                              {"steps", steps / samples * samples},
                              {"samples", samples},
                              {"bodies", w.hosts.size()},
                              {"subspheres", w.subs.size()},
                              {"drag_on", s.drag > 0.0},
                              {"start", to_json(start)},
                              {"mean_over_run",
                               {{"contacts", contacts / samples}, {"wall_contacts", wall_contacts / samples}}},
                              {"end", to_json(end)}};
    const std::filesystem::path check = with_suffix(data, ".check.json");
    write_text(check, j.dump(2) + "\n");
    fmt::print("wrote the LAMMPS case ({} bodies, {} sub-discs, after {} filling steps, dt = {:.6g} s):\n",
               w.hosts.size(), w.subs.size(), warmup, s.dt);
    fmt::print("  {}\n  {}\n  {}\n  {}\n", f.data.string(), f.bodies.string(), f.params.string(), f.walls.string());
    fmt::print("and sipdem's figures of the same {} steps from that state: {}\n", steps / samples * samples,
               check.string());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: --lammps-data: {}\n", e.what());
    return 1;
  }
}

}  // namespace sipdem
