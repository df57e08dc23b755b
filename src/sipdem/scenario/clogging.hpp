#pragma once
// The clogging protocol of the silo (docs/model.md): a clog is detected when no grain has
// left for the detect time, or when the bed has come to rest; it is recorded as the end
// of an avalanche with its arch and broken by the case's perturbation (an upward blow at the orifice, or a vertical shaking of the silo),
// which starts the next avalanche.
#include <string>

#include "sipdem/io/byte_codec.hpp"
#include "sipdem/scenario/run.hpp"

namespace sipdem {

// The protocol's state between steps; times since the start of filling.
struct ClogState {
  double avalanche_start = 0.0;  // s, opening or the start of the perturbation that began it
  int discharged_at_start = 0;   // exits before the avalanche
  double perturb_start = -1.0;   // s, the running perturbation's start (< 0: none running)
  double perturb_end = -1.0;     // s, the latest perturbation's end (< 0: none yet)
  OutletSums pending;            // outlet samples since the latest exit (silo_measures.hpp)
};

// Whether the silo is clogged now, `since` the latest exit, the opening or the end of the
// latest perturbation: no exit for the detect time, or, with kinetic_energy_threshold
// eps > 0, the bed's kinetic energy (hosts above the orifice plane, measure/bed.hpp)
// below eps M g d_eq, M the bed's mass, once a fall time sqrt(2 d_eq / g) has passed.
bool clog_detected(const World& w, const ResolvedCase& c, double since);

// The shaking's duration: clogging.vibrate_duration rounded up to whole periods, so that
// the walls end at rest where they started.
double vibrate_time(const CloggingDef& p);

// Before a discharge step: drives the running perturbation or ends it, and detects a clog
// (clog_detected since max(last_exit, end of the latest perturbation)), which records the
// avalanche with its arch (arch.hpp), drops the pending outlet samples (taken in the clog)
// and starts the perturbation. Returns "avalanches"
// when the case's number of avalanches is reached, else "".
std::string drive_clogging(RunState& st, const ResolvedCase& c, ClogState& cs, double last_exit);

void put_clog_state(ByteWriter& w, const ClogState& cs);
ClogState get_clog_state(ByteReader& r);

}  // namespace sipdem
