#include "sipdem/integrate/siphpm.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "sipdem/geometry/packed_vec2.hpp"
#include "sipdem/neighbor/work_split.hpp"

namespace sipdem {

namespace {

Propagators make_propagators(const RestoringSpring& r, double k_c, double dt) {
  Propagators t;
  for (int n = 0; n <= max_linearised_touching; ++n) {
    const double k = r.k_r + n * k_c;
    const OscillatorStep st = OscillatorStep::make(k / r.m_p, 0.5 * r.eta_r / r.m_p, dt);
    const double e = (1.0 - st.a) / k, mu = -st.c / k;
    t[static_cast<size_t>(n)] = {splat(st.a),  splat(st.b),  splat(st.c),
                                 splat(st.d),  splat(1.0 / k), splat(n * k_c),
                                 splat(e),     splat(e * (n * k_c) + st.a),
                                 splat(mu),    splat(st.c + mu * (n * k_c))};
  }
  return t;
}

// Forms every shape's propagators where dt, k_c or the springs differ from the cache's.
void update_propagators(RestoringPropagators& cache, const SiphpmParams& p, double dt) {
  if (cache.dt == dt && cache.k_c == p.k_c && cache.springs == p.springs) return;
  cache.dt = dt;
  cache.k_c = p.k_c;
  cache.springs = p.springs;
  cache.by_shape.clear();
  for (const RestoringSpring& r : p.springs) cache.by_shape.push_back(make_propagators(r, p.k_c, dt));
}

// One host as its sub-spheres' anchors see it: pose at t + dt, velocities at the half
// step, accelerations from the forces of the previous step.
struct AnchorFrame {
  PackedVec2 V, A;
  double om, alpha, c, s;
};

// Eq. 7 in the anchor frame for sub-sphere m, any force on it, either integrator:
// m_p dzeta'' = F_{i,m} + R + m_p (g - a_anchor), with R by eq. 4 and m_p, k_r, eta_r
// of its host's shape (`sp`, propagators `t`). `r` is its lever
// R(phi_i) s_m. In PackedVec2: x and y at once, the same bits as the Vec2 form. The exact
// integrator without the reaction takes the same step written out as a linear map per
// host (ForcedStepMap); this form serves the explicit integrator and the reaction, which
// need the rate and lever of each sub-sphere.
struct PackedDeviation {
  PackedVec2 z, zv;
};
[[gnu::always_inline]] inline PackedDeviation advance_one(const AnchorFrame& f, PackedVec2 f_c, int32_t touching,
                                                          PackedVec2 z, PackedVec2 zv, PackedVec2 r, Vec2 g,
                                                          const RestoringSpring& sp, const SiphpmParams& p,
                                                          const Propagators& t, double dt) {
  const PackedVec2 a_anchor = f.A + swapped(r) * perp_factor(f.alpha) - r * (f.om * f.om);
  const PackedVec2 drive = f_c + (packed(g) - a_anchor) * sp.m_p;
  if (p.integrator == RestoringIntegrator::exact) {
    const Linearised& st = t[static_cast<size_t>(std::min(touching, max_linearised_touching))];
    const PackedVec2 z_eq = (drive + z * st.k_lin) * st.inv_k;
    const PackedVec2 y0 = z - z_eq;
    return {z_eq + y0 * st.a + zv * st.b, y0 * st.c + zv * st.d};
  }
  zv += (drive + restoring_force(sp.k_r, sp.eta_r, z, zv)) * (dt / sp.m_p);
  return {z + zv * dt, zv};
}

// The free response advanced by one step: advance_one with F = 0 (so K = k_r) applied to
// the affine map. Its equilibrium z_eq = m_p (g - a_anchor(s)) / k_r is itself affine in s:
//     z_eq(s) = G + s.x (P, -Q) + s.y (Q, P),  G = q (g - A),  P = w c + a s,  Q = a c - w s,
//     q = m_p / k_r,  w = q Omega^2,  a = q alpha  (c, s = cos, sin phi_i),
// and each part of the map takes the oscillator step of advance_one,
//     dzeta' = (1 - st.a) z_eq + st.a dzeta + st.b dzeta_dot,
//     dzeta_dot' = -st.c z_eq + st.c dzeta + st.d dzeta_dot.
// The s.y part of z_eq is the s.x part turned by 90 degrees, and the step's coefficients
// are scalars, so the s.y columns of the map stay the s.x columns turned (from zero, and
// rounding is symmetric in sign, so to the bit): they are not advanced, nor stored
// (maps_of forms them).
// In PackedVec2, as advance_one (the same bits as the Vec2 form).
void advance_free_response(FreeResponse& h, const AnchorFrame& f, Vec2 g, const RestoringSpring& sp,
                           const Propagators& t) {
  const Linearised& st = t[0];  // no contact: K = k_r
  const double q = sp.m_p * st.inv_k[0];
  const double w = q * f.om * f.om, a = q * f.alpha;
  const double P = w * f.c + a * f.s, Q = a * f.c - w * f.s;
  const auto advance = [&](Vec2& z, Vec2& v, PackedVec2 z_eq) {
    const PackedVec2 z_old = packed(z), v_old = packed(v);
    store(z, z_eq * (1.0 - st.a) + z_old * st.a + v_old * st.b);
    store(v, z_eq * -st.c + z_old * st.c + v_old * st.d);
  };
  advance(h.z0, h.v0, (packed(g) - f.A) * q);
  advance(h.z_sx, h.v_sx, packed(P, -Q));
}

// The arrays the update reads and writes, as raw pointers held in registers: reached
// through the vectors, every store of a Vec2 (a memcpy, packed_vec2.hpp, which may alias
// anything) would reload each data pointer.
struct UpdateArrays {
  const double *x, *y, *vx, *vy, *fx, *fy, *omega, *torque, *inv_mass, *inv_inertia, *reach, *cos, *sin;
  const int32_t *sub_begin, *shape;
  FreeResponse* response;
  FreeFrame* frames;
  int32_t *perturbed_count, *perturbed_list;
  const double *ox, *oy, *radius;
  FreeSubSphereState* free_sub_state;
  int16_t *touching, *perturbed;
  Vec2 *prev_v, *placement_offset;

  UpdateArrays(World& w, FreeMotion& free, const HostRotations& rot)
      : x(w.hosts.x.data()), y(w.hosts.y.data()), vx(w.hosts.vx.data()), vy(w.hosts.vy.data()),
        fx(w.hosts.fx.data()), fy(w.hosts.fy.data()), omega(w.hosts.omega.data()), torque(w.hosts.torque.data()),
        inv_mass(w.hosts.inv_mass.data()), inv_inertia(w.hosts.inv_inertia.data()), reach(w.hosts.reach.data()),
        cos(rot.cos.data()), sin(rot.sin.data()), sub_begin(w.hosts.sub_begin.data()), shape(w.hosts.shape.data()),
        response(w.hosts.free_response.data()), frames(free.frames.data()),
        perturbed_count(free.perturbed.count.data()), perturbed_list(free.perturbed.sub.data()), ox(w.subs.ox.data()),
        oy(w.subs.oy.data()), radius(w.subs.radius.data()),
        free_sub_state(w.subs.free_sub_state.data()),
        touching(w.subs.touching.data()), perturbed(w.subs.perturbed.data()), prev_v(w.subs.prev_v.data()),
        placement_offset(w.subs.placement_offset.data()) {}
};

// A free response's maps with their s.y columns formed (perp of the s.x columns: exact,
// as the negation), once per host, for the sub-spheres that evaluate it at their s.
struct ResponseMaps {
  PackedVec2 z0, z_sx, z_sy, v0, v_sx, v_sy;
};
[[gnu::always_inline]] inline PackedVec2 turned(PackedVec2 column) { return swapped(column) * perp_factor(1.0); }
[[gnu::always_inline]] inline PackedVec2 turned(Vec2 column) { return turned(packed(column)); }
[[gnu::always_inline]] inline ResponseMaps maps_of(const FreeResponse& r) {
  return {packed(r.z0), packed(r.z_sx), turned(r.z_sx), packed(r.v0), packed(r.v_sx), turned(r.v_sx)};
}
[[gnu::always_inline]] inline PackedVec2 response_z(const ResponseMaps& h, PackedVec2 s) {
  return h.z0 + h.z_sx * s[0] + h.z_sy * s[1];
}
[[gnu::always_inline]] inline PackedVec2 response_zv(const ResponseMaps& h, PackedVec2 s) {
  return h.v0 + h.v_sx * s[0] + h.v_sy * s[1];
}

// One host's free frame (free_motion.hpp) from its pose (X, cos and sin phi), velocities
// and free response.
[[gnu::always_inline]] inline FreeFrame free_frame(const FreeResponse& r, Vec2 X, Vec2 V, double om, double c,
                                                   double s) {
  return {X.x + r.z0.x, X.y + r.z0.y, c + r.z_sx.x, s + r.z_sx.y, V.x + r.v0.x, V.y + r.v0.y, -om * s + r.v_sx.x,
          om * c + r.v_sx.y};
}
[[gnu::always_inline]] inline FreeFrame free_frame(const Hosts& h, size_t i, double c, double s) {
  return free_frame(h.free_response[i], {h.x[i], h.y[i]}, {h.vx[i], h.vy[i]}, h.omega[i], c, s);
}

// How the update treats one host's perturbed sub-spheres.
struct StepContext {
  const AnchorFrame& f;
  ResponseMaps before;  // the free response at the start of the step
  ResponseMaps after;   // and at its end
  PackedVec2 inv_rotation_c, inv_rotation_s;  // R'^-1 of the frame at the end, as rotated() factors
  double vc, vs;                         // the frame's velocity map
  bool keep_all;               // never dropped, always by the whole deviation (steps_every_subsphere)
  // advance_one's drive without the contact force, m_p (g - a_anchor(s)) = g_part + s_part s,
  // s_part a column (as z_sx): m_p (g - A) and -m_p (-Omega^2 + i alpha) (c + i s)
  PackedVec2 g_part, s_part;
};

// ForcedStepMap: the exact step of one host's sub-spheres with a force on them, for one
// touching count, as a linear map. It is advance_one with the free response before and
// after it, written out: with Z = dzeta_free(s) + y, the drive and z_eq
// affine in s and Z, the new offset is linear in (F_{i,m}, y, y', 1, s),
//     y'  = e F + beta y + b y' + p0 + p1 s,   y_dot' = mu F + gamma y + d y' + q0 + q1 s,
// with e, beta, b, mu, gamma, d of the touching count n alone (Linearised) and p, q of
// the host and n: p0 = e g_part + beta z0 + b v0 - z0', p1 = e s_part + beta z_sx +
// b v_sx - z_sx', and q likewise with (mu, gamma, d) and v0', v_sx' (primes: the free
// response at the end of the step; a column times s is s.x column + s.y turned column).
// A host's forced sub-spheres share a few touching counts, so the maps are formed once
// per count met (ForcedStepMapCache) and each forced sub-sphere costs twelve products.
struct ForcedStepMap {
  // n's (Linearised), copied beside the host's: the sub-sphere's step then reads one record
  PackedVec2 e, beta, b, mu, gamma, d;
  PackedVec2 p0, p1, p1_turned, q0, q1, q1_turned;
};
ForcedStepMap forced_step_map(const Linearised& st, const StepContext& x) {
  const ResponseMaps &b = x.before, &a = x.after;
  const PackedVec2 p1 = x.s_part * st.e + b.z_sx * st.beta + b.v_sx * st.b - a.z_sx;
  const PackedVec2 q1 = x.s_part * st.mu + b.z_sx * st.gamma + b.v_sx * st.d - a.v_sx;
  return {st.e,
          st.beta,
          st.b,
          st.mu,
          st.gamma,
          st.d,
          x.g_part * st.e + b.z0 * st.beta + b.v0 * st.b - a.z0,
          p1,
          turned(p1),
          x.g_part * st.mu + b.z0 * st.gamma + b.v0 * st.d - a.v0,
          q1,
          turned(q1)};
}
// One host's forced-step maps, by touching count, formed when first needed.
struct ForcedStepMapCache {
  std::array<ForcedStepMap, max_linearised_touching + 1> by_touching;
  uint32_t formed = 0;  // bit n: by_touching[n] is this host's

  const ForcedStepMap& get(size_t n, const Linearised& st, const StepContext& x) {
    if (!(formed >> n & 1u)) {
      by_touching[n] = forced_step_map(st, x);
      formed |= 1u << n;
    }
    return by_touching[n];
  }
};

// Steps sub-sphere m of host i by eq. 7 (and with the reaction on, adds its R to the
// host's sums), and stores its offset from the free response and its placement offset.
// With a force on it, by its whole deviation dzeta = dzeta_free(s) + y; without one, by
// Phi on y alone (the same in exact arithmetic, and y then decays to zero in floating
// point too instead of to the round-off of dzeta). Its force sums, read here as the
// step's drive, are cleared for the contact stage to fill. Returns false if it is to be
// dropped (its offset has died out: then it is set to zero, and m placed at s); updates
// the maxima of |dzeta|^2 (advance_one, which forms dzeta) and |y|^2 (the others).
// `Linear`: the exact integrator without the reaction (uses_free_response), by ForcedStepMap;
// otherwise by advance_one.
template <bool Linear>
[[gnu::always_inline]] inline bool step_subsphere(const UpdateArrays& b, size_t m, size_t i, const StepContext& x,
                                                  ForcedStepMapCache& step_maps, Vec2 g, const RestoringSpring& sp,
                                                  const SiphpmParams& p, const Propagators& t, double dt, double inv_w2,
                                                  RestoringReaction& reaction, double& forced_sq, double& offset_sq) {
  const PackedVec2 s = packed(b.ox[m], b.oy[m]);
  FreeSubSphereState& o = b.free_sub_state[m];
  const PackedVec2 f_c = packed(o.force);
  const int32_t touching = b.touching[m];
  PackedVec2 y = packed(o.dzeta), yv = packed(o.dzeta_rate);
  if (!x.keep_all && touching == 0 && f_c[0] == 0.0 && f_c[1] == 0.0) {
    const Linearised& phi = t[0];
    const PackedVec2 y1 = y * phi.a + yv * phi.b;
    yv = y * phi.c + yv * phi.d;
    y = y1;
    const double r_s = b.radius[m];  // below 1e-24 d_s: (1e-24 d_s)^2 = 4e-48 r_s^2
    if (dot(y, y) + dot(yv, yv) * inv_w2 < 4e-48 * r_s * r_s) {
      o = {};
      b.placement_offset[m] = {b.ox[m], b.oy[m]};
      b.perturbed[m] = 0;
      return false;
    }
    offset_sq = std::max(offset_sq, dot(y, y));
  } else if constexpr (Linear) {
    const size_t n = static_cast<size_t>(std::min(touching, max_linearised_touching));
    const ForcedStepMap& fm = step_maps.get(n, t[n], x);
    const PackedVec2 y1 = f_c * fm.e + y * fm.beta + yv * fm.b + fm.p0 + fm.p1 * s[0] + fm.p1_turned * s[1];
    yv = f_c * fm.mu + y * fm.gamma + yv * fm.d + fm.q0 + fm.q1 * s[0] + fm.q1_turned * s[1];
    y = y1;
    offset_sq = std::max(offset_sq, dot(y, y));  // its |dzeta| within the free response's bound plus |y|
  } else {
    const PackedVec2 r = rotated(s, x.f.c, x.f.s);
    const PackedDeviation d = advance_one(x.f, f_c, touching, response_z(x.before, s) + y,
                                        response_zv(x.before, s) + yv, r, g, sp, p, t, dt);
    if (p.reaction) {  // the R of the step that balances m_p dv = (F + R + m_p g) dt
      const PackedVec2 v = x.f.V + swapped(r) * perp_factor(x.f.om) + d.zv;
      const Vec2 R = vec2((v - packed(b.prev_v[m])) * (sp.m_p / dt) - f_c - packed(g) * sp.m_p);
      store(b.prev_v[m], v);
      reaction.fx[i] += R.x;
      reaction.fy[i] += R.y;
      reaction.torque[i] += cross(vec2(r), R);
    }
    forced_sq = std::max(forced_sq, dot(d.z, d.z));
    y = d.z - response_z(x.after, s);
    yv = d.zv - response_zv(x.after, s);
  }
  o.force = {};  // read as this step's drive; the contact stage refills it (zero if unforced)
  b.touching[m] = 0;
  store(o.dzeta, y);
  store(o.dzeta_rate, yv);
  const PackedVec2 q = y * x.inv_rotation_c + swapped(y) * x.inv_rotation_s;  // R'^-1 y
  store(b.placement_offset[m], s + q);
  store(o.placement_velocity, yv - rotated(q, x.vc, x.vs));
  return true;
}

// A bound on the largest |dzeta| the update leaves, from maxima of squares rooted once
// at the end (a root per host or sub-sphere would sit in the loop's chain): the largest
// |dzeta|^2 of a sub-sphere advanced by advance_one, and over the hosts, the largest
// |z0|^2 and reach^2 |z_sx|^2, and the largest |y|^2 of the others. Any other sub-sphere
// is within |z0| + reach (|z_sx| + |z_sy|) + |y| of its anchor (s within reach; z_sy =
// perp(z_sx)), so within the sum of the largest of each term. (The forced sub-spheres of
// the linear step count by |y| too, so that step need not form dzeta: the bound exceeds
// their largest |dzeta| by at most the free response's part, and list_staleness only
// needs a bound.)
double deviation_bound(double forced_sq, double z0_sq, double slope_sq, double offset_sq) {
  return std::max(std::sqrt(forced_sq), std::sqrt(z0_sq) + 2.0 * std::sqrt(slope_sq) + std::sqrt(offset_sq));
}

}  // namespace

bool uses_free_response(const SiphpmParams& p) { return p.integrator == RestoringIntegrator::exact && !p.reaction; }

bool steps_every_subsphere(const SiphpmParams& p) { return !uses_free_response(p) || p.step_all; }

namespace {

// The update of every host, `Linear` as step_subsphere's. One instantiation per form, so
// that each carries only the state its sub-sphere step reads.
template <bool Linear>
double advance_all_hosts(World& w, FreeMotion& free, const HostRotations& rot, const SiphpmParams& p, double dt,
                         RestoringReaction& reaction, const RestoringPropagators& cache,
                         const HostWork& host_work) {
  const Vec2 g = w.gravity;
  const bool keep_all = steps_every_subsphere(p);
  const long nh = static_cast<long>(w.hosts.size());
  double forced_sq = 0.0, z0_sq = 0.0, slope_sq = 0.0, offset_sq = 0.0;  // deviation_bound's parts
#pragma omp parallel reduction(max : forced_sq, z0_sq, slope_sq, offset_sq)
  {
    const UpdateArrays a(w, free, rot);
    // The contact stage's split: one contiguous range of hosts per thread, so each thread
    // updates the sub-spheres its contact stage reads. (Each host's work is its own and
    // the reductions are maxima, so the split changes no bit.)
    const HostRange range = thread_work_range(host_work, nh);
    for (long il = range.begin; il < range.end; ++il) {
      const size_t i = static_cast<size_t>(il);
      const size_t shape = static_cast<size_t>(a.shape[i]);
      const RestoringSpring& sp = p.springs[shape];
      const Propagators& t = cache.by_shape[shape];
      const double inv_m = a.inv_mass[i];
      const AnchorFrame f{.V = packed(a.vx[i], a.vy[i]),
                          .A = packed(a.fx[i], a.fy[i]) * inv_m,
                          .om = a.omega[i],
                          .alpha = a.torque[i] * a.inv_inertia[i],
                          .c = a.cos[i],
                          .s = a.sin[i]};
      FreeResponse& fr = a.response[i];
      const ResponseMaps before = maps_of(fr);
      if constexpr (Linear) advance_free_response(fr, f, g, sp, t);
      const FreeFrame ff = free_frame(fr, {a.x[i], a.y[i]}, vec2(f.V), f.om, f.c, f.s);
      a.frames[i] = ff;
      z0_sq = std::max(z0_sq, dot(fr.z0, fr.z0));
      slope_sq = std::max(slope_sq, a.reach[i] * a.reach[i] * dot(fr.z_sx, fr.z_sx));
      int32_t* list = a.perturbed_list + a.sub_begin[i];
      const int32_t n = a.perturbed_count[i];
      if (n == 0) continue;
      const double inv_det = 1.0 / (ff.c * ff.c + ff.s * ff.s);
      const double om2 = f.om * f.om;
      const StepContext x{f,
                          before,
                          maps_of(fr),
                          splat(ff.c * inv_det),
                          perp_factor(-ff.s * inv_det),
                          ff.vc,
                          ff.vs,
                          keep_all,
                          (packed(g) - f.A) * sp.m_p,
                          packed(om2 * f.c + f.alpha * f.s, om2 * f.s - f.alpha * f.c) * sp.m_p};
      const double inv_w2 = sp.m_p / sp.k_r;
      ForcedStepMapCache step_maps;
      int32_t kept = 0;
      double host_forced_sq = 0.0, host_offset_sq = 0.0;  // in registers, not the reduction's memory
      for (int32_t k = 0; k < n; ++k) {
        const size_t m = static_cast<size_t>(list[k]);
        if (!step_subsphere<Linear>(a, m, i, x, step_maps, g, sp, p, t, dt, inv_w2, reaction, host_forced_sq,
                                    host_offset_sq))
          continue;
        if (kept != k) list[kept] = list[k];
        ++kept;
      }
      // The list and its count are written only where one dropped out: the lines at the
      // ends of a chunk's hosts are shared with the next chunk's, which the other thread
      // writes.
      if (kept != n) a.perturbed_count[i] = kept;
      forced_sq = std::max(forced_sq, host_forced_sq);
      offset_sq = std::max(offset_sq, host_offset_sq);
    }
  }
  return deviation_bound(forced_sq, z0_sq, slope_sq, offset_sq);
}

}  // namespace

double advance_subspheres_siphpm(World& w, FreeMotion& free, const HostRotations& rot, const SiphpmParams& p,
                                 double dt, RestoringReaction& reaction, RestoringPropagators& cache,
                                 const HostWork& host_work) {
  if (p.reaction) {
    reaction.fx.assign(w.hosts.size(), 0.0);
    reaction.fy.assign(w.hosts.size(), 0.0);
    reaction.torque.assign(w.hosts.size(), 0.0);
  }
  free.frames.resize(w.hosts.size());
  update_propagators(cache, p, dt);
  if (uses_free_response(p)) return advance_all_hosts<true>(w, free, rot, p, dt, reaction, cache, host_work);
  return advance_all_hosts<false>(w, free, rot, p, dt, reaction, cache, host_work);
}

void index_perturbed_subspheres(World& w, const SiphpmParams& p, PerturbedSubSpheres& out) {
  const Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  if (steps_every_subsphere(p)) std::fill(b.perturbed.begin(), b.perturbed.end(), 1);
  out.count.assign(h.size(), 0);
  out.sub.resize(b.size());
  for (size_t i = 0; i < h.size(); ++i) {
    int32_t* list = out.sub.data() + h.sub_begin[i];
    for (int32_t m = h.sub_begin[i]; m < h.sub_begin[i] + h.sub_count[i]; ++m)
      if (b.perturbed[static_cast<size_t>(m)]) list[out.count[i]++] = m;
  }
}

void compute_free_frames(const World& w, const HostRotations& rot, FreeFrames& out) {
  out.resize(w.hosts.size());
  for (size_t i = 0; i < w.hosts.size(); ++i) out[i] = free_frame(w.hosts, i, rot.cos[i], rot.sin[i]);
}

Deviation deviation_of(const World& w, size_t m) {
  const SubSpheres& b = w.subs;
  const FreeResponse& fr = w.hosts.free_response[static_cast<size_t>(b.host[m])];
  const PackedVec2 s = packed(b.ox[m], b.oy[m]);
  const ResponseMaps maps = maps_of(fr);
  const FreeSubSphereState& o = b.free_sub_state[m];
  return {vec2(response_z(maps, s) + packed(o.dzeta)), vec2(response_zv(maps, s) + packed(o.dzeta_rate))};
}

void place_subspheres_siphpm(World& w) {
  const Hosts& h = w.hosts;
  SubSpheres& b = w.subs;
  const long nh = static_cast<long>(h.size());
#pragma omp parallel for schedule(static)
  for (long il = 0; il < nh; ++il) {
    const size_t i = static_cast<size_t>(il);
    // the contact stage's frame, from the same cos and sin
    const Rotation r = host_rotation(h.angle[i]);
    const FreeFrame f = free_frame(h, i, r.cos, r.sin);
    for (int32_t mi = h.sub_begin[i]; mi < h.sub_begin[i] + h.sub_count[i]; ++mi) {
      const size_t m = static_cast<size_t>(mi);
      const Vec2 x = frame_position(f, b.placement_offset[m]);
      const Vec2 v = frame_velocity(f, b.placement_offset[m], b.free_sub_state[m].placement_velocity);
      b.x[m] = x.x;
      b.y[m] = x.y;
      b.vx[m] = v.x;
      b.vy[m] = v.y;
    }
  }
}

SkinDeviation skin_deviation(const World& w) {
  SkinDeviation d;
  const SubSpheres& b = w.subs;
  if (!b.free_state) return d;  // rigid: no deviations
  for (size_t m = 0; m < b.size(); ++m) {
    const double z = norm(deviation_of(w, m).z);
    d.max = std::max(d.max, z);
    d.mean += z;
  }
  if (b.size() > 0) d.mean /= static_cast<double>(b.size());
  return d;
}

}  // namespace sipdem
