#include "sipdem/integrate/siphpm.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "sipdem/physics/restoring_spring.hpp"

namespace sipdem {

double advance_subspheres_siphpm(World& w, const SiphpmParams& p, double dt) {
  const Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  // Propagators for 0..8 touching contacts: K = k_r + n k_c (the drive's linearisation).
  constexpr int max_n = 8;
  std::vector<OscillatorStep> table;
  std::vector<double> inv_stiffness;  // 1 / (k_r + n k_c): no division per sub-sphere
  for (int n = 0; n <= max_n; ++n) {
    table.push_back(OscillatorStep::make((p.k_r + n * p.k_c) / p.m_p, 0.5 * p.eta_r / p.m_p, dt));
    inv_stiffness.push_back(1.0 / (p.k_r + n * p.k_c));
  }
  const Vec2 g = w.gravity;
  const long nh = static_cast<long>(h.size());
  // The largest |dzeta|^2, rooted once at the end (the root is monotonic, so the same
  // value): a root per sub-sphere in the loop's dependency chain cost a fifth of it.
  double worst_sq = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst_sq)
  for (long il = 0; il < nh; ++il) {
    const size_t i = static_cast<size_t>(il);
    const Vec2 X{h.x[i], h.y[i]};
    const Vec2 V{h.vx[i], h.vy[i]};
    const double om = h.omega[i];
    const Vec2 A = Vec2{h.fx[i], h.fy[i]} * h.inv_mass[i];
    const double alpha = h.torque[i] * h.inv_inertia[i];
    const double c = std::cos(h.angle[i]), s = std::sin(h.angle[i]);
    const size_t end = static_cast<size_t>(h.sub_begin[i] + h.sub_count[i]);
    for (size_t m = static_cast<size_t>(h.sub_begin[i]); m < end; ++m) {
      const Vec2 r = rotate(Vec2{b.ox[m], b.oy[m]}, c, s);
      const Vec2 u = V + cross(om, r);
      const Vec2 a_anchor = A + cross(alpha, r) - r * (om * om);
      const Vec2 f_c{b.fx[m], b.fy[m]};
      const Vec2 drive = f_c + (g - a_anchor) * p.m_p;  // m_p dzeta'' = drive + R
      Vec2 z{b.zx[m], b.zy[m]}, zv{b.zvx[m], b.zvy[m]};
      if (p.integrator == RestoringIntegrator::exact) {
        const int n = std::min(b.touching[m], max_n);
        const double k_lin = n * p.k_c;
        const Vec2 z_eq = (drive + z * k_lin) * inv_stiffness[static_cast<size_t>(n)];
        const OscillatorStep& st = table[static_cast<size_t>(n)];
        const Vec2 y0 = z - z_eq;
        z = z_eq + y0 * st.a + zv * st.b;
        zv = y0 * st.c + zv * st.d;
      } else {
        zv += (drive + restoring_force(p.k_r, p.eta_r, z, zv)) * (dt / p.m_p);
        z += zv * dt;
      }
      const Vec2 x = X + r + z, v = u + zv;
      if (p.reaction) {  // effective R of the step, m_p dv = (F + R + m_p g) dt, for the host's reaction
        const Vec2 R = (v - Vec2{b.vx[m], b.vy[m]}) * (p.m_p / dt) - f_c - g * p.m_p;
        b.rx[m] = R.x;
        b.ry[m] = R.y;
      }
      b.x[m] = x.x;
      b.y[m] = x.y;
      b.vx[m] = v.x;
      b.vy[m] = v.y;
      b.zx[m] = z.x;
      b.zy[m] = z.y;
      b.zvx[m] = zv.x;
      b.zvy[m] = zv.y;
      worst_sq = std::max(worst_sq, dot(z, z));
    }
  }
  return std::sqrt(worst_sq);
}

}  // namespace sipdem
