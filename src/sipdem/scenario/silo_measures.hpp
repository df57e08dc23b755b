#pragma once
// The measures a hopper run takes of its outlet and its residual heap
// (measure/outlet_profile.hpp, measure/heap.hpp), when it takes them, and the outlet
// sums in checkpoints.
#include "sipdem/io/byte_codec.hpp"
#include "sipdem/measure/discharge.hpp"
#include "sipdem/measure/heap.hpp"
#include "sipdem/measure/outlet_profile.hpp"
#include "sipdem/scenario/clogging.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

// The case's band: outlet.bins across D_o, outlet.band d_eq high.
OutletBand outlet_band(const ResolvedCase& c);

// After a step: one sample of the outlet profile if the run is in its steady window,
// from the first exit to the end with refill, else while 20-80 % of the charge has left.
// Under the clogging protocol only while the bed flows: none while a perturbation runs,
// and those since the latest exit wait in cs.pending until an exit (`exited`: in this
// step) shows the bed still flowed; a detected clog drops them (drive_clogging).
void sample_outlet_window(RunState& st, const ResolvedCase& c, ClogState& cs, bool exited);

// The outlet sums in checkpoints (the run's, and the clogging protocol's pending samples).
void put_outlet(ByteWriter& w, const OutletSums& s);
OutletSums get_outlet(ByteReader& r);

// Whether the run measures a residual heap: a flat-bottomed silo without refill.
bool measures_heap(const HopperCase& d);

// At the stop: the residual heap, if the case measures one and the orifice was opened.
void measure_residual_heap(RunState& st, const ResolvedCase& c);

}  // namespace sipdem
