#pragma once
// The contact law of a sub-sphere pair (paper eq. 1-3), as a small pure function.
//
//   F_n = max(0, k_n delta - eta_n v_n)                   (eq. 1, normal part, no tension)
//   xi  <- xi + v_t dt;  F_t = -k_t xi - eta_t v_t        (eq. 1, tangential part: a
//                                                           Cundall-Strack spring with history)
//   |F_t| <= mu F_n, and in slip xi = -F_t / k_t           (eq. 3, Coulomb cap)
//
// n is the unit normal pointing from the partner to this sub-sphere, t = perp(n), and
// v_rel is the velocity of this side's contact point minus the partner's: v_n = v_rel.n
// (negative while approaching), v_t = v_rel.t. The force returned acts on this side; the
// partner receives its negative. The tangential history xi is a scalar along t: in 2D
// the tangent plane is a line, so the spring turns with the contact normal for free.
//
// In slip the spring is set to carry the whole sliding force (xi = -F_t/k_t), so that
// the stored spring never exceeds the Coulomb bound and a reversal starts from it.
#include <algorithm>
#include <cmath>
#include <string>

#include "sipdem/geometry/vec2.hpp"

namespace sipdem {

// How the dashpots of eq. 1 are sized where n sub-sphere pairs touch between the same two
// hosts (or a host and a wall) at once, as along a face: n springs and dashpots in
// parallel have n k and n eta, so a face contact's damping ratio is sqrt(n) zeta.
enum class Damping {
  per_subsphere_pair,  // every pair has eta = 2 zeta sqrt(k m_eff) (the paper's model)
  per_host_pair,       // each of the n pairs has eta / sqrt(n): the host contact has zeta, whatever n
};

inline std::string to_string(Damping d) {
  return d == Damping::per_host_pair ? "per_host_pair" : "per_subsphere_pair";
}

struct ContactCoefficients {
  double k_n;    // N/m, normal spring k_c
  double k_t;    // N/m, tangential spring
  double eta_n;  // N s/m, normal dashpot eta_c
  double eta_t;  // N s/m, tangential dashpot
  double mu;     // Coulomb friction coefficient, >= 0
};

struct ContactForce {
  Vec2 force;     // on this side, N
  double normal;  // F_n >= 0, N
  double tangential;  // F_t along t, N
};

inline ContactForce contact_force(const ContactCoefficients& c, Vec2 n, double overlap, Vec2 v_rel,
                                  double dt, double& xi) {
  const Vec2 t = perp(n);
  const double v_n = dot(v_rel, n);
  const double v_t = dot(v_rel, t);
  const double f_n = std::max(0.0, c.k_n * overlap - c.eta_n * v_n);
  xi += v_t * dt;
  double f_t = -c.k_t * xi - c.eta_t * v_t;
  const double f_max = c.mu * f_n;
  if (std::abs(f_t) > f_max) {
    f_t = std::copysign(f_max, f_t);
    xi = -f_t / c.k_t;
  }
  return {n * f_n + t * f_t, f_n, f_t};
}

}  // namespace sipdem
