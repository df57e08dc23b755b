#include "sipdem/scenario/silo_measures.hpp"

namespace sipdem {

OutletBand outlet_band(const ResolvedCase& c) {
  return {c.def.hopper.orifice, c.def.outlet.band * c.props.equivalent_diameter, c.def.outlet.bins};
}

void sample_outlet_window(RunState& st, const ResolvedCase& c, ClogState& cs, bool exited) {
  RunResult& r = st.result;
  if (st.phase != Phase::discharge) return;
  const double fraction = r.inserted > 0 ? static_cast<double>(r.discharged) / r.inserted : 0.0;
  const bool steady = c.def.hopper.refill ? r.discharged > 0
                                          : fraction >= steady_fraction_lo && fraction <= steady_fraction_hi;
  if (!steady) return;
  if (c.def.clogging.unclog == Unclog::none) return sample_outlet(st.world, outlet_band(c), r.outlet);
  if (cs.perturb_start >= 0.0) return;
  sample_outlet(st.world, outlet_band(c), cs.pending);
  if (!exited) return;
  add_outlet_sums(r.outlet, cs.pending);
  cs.pending = {};
}

void put_outlet(ByteWriter& w, const OutletSums& s) {
  w.i32(s.samples);
  w.f64s(s.solid);
  w.f64s(s.mass);
  w.f64s(s.momentum);
  w.i32s(s.occupied);
}

OutletSums get_outlet(ByteReader& r) {
  OutletSums s;
  s.samples = r.i32();
  s.solid = r.f64s();
  s.mass = r.f64s();
  s.momentum = r.f64s();
  s.occupied = r.i32s();
  if (s.mass.size() != s.solid.size() || s.momentum.size() != s.solid.size() || s.occupied.size() != s.solid.size())
    throw DecodeError("the outlet profile's bins do not agree in number: corrupt");
  return s;
}

bool measures_heap(const HopperCase& d) { return d.hopper.base_angle == 0.0 && !d.hopper.refill; }

void measure_residual_heap(RunState& st, const ResolvedCase& c) {
  if (!measures_heap(c.def) || st.result.t_open < 0.0) return;
  st.result.heap = residual_heap(st.world, c.def.hopper.width, c.def.hopper.orifice, c.props.equivalent_diameter);
}

}  // namespace sipdem
