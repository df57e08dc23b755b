"""Reading a finished run's files: summary.json, discharge.csv and series.csv of an
output directory (of `sipdem run` or of a Simulation with out=), as tables (DataFrames
when pandas is installed). Usage: read_outputs.py [DIR]; without DIR it first runs the
small hopper into out/py_small."""
import json
import os
import sys

import numpy as np

import sipdem
from sipdem.tables import read_csv

out = sys.argv[1] if len(sys.argv) > 1 else "out/py_small"
if not os.path.exists(os.path.join(out, "summary.json")):
    sipdem.Simulation("examples/small_hopper.toml", out=out, force=True, threads=1).run(progress=True)

with open(os.path.join(out, "summary.json")) as f:
    summary = json.load(f)
discharge = read_csv(os.path.join(out, "discharge.csv"))
series = read_csv(os.path.join(out, "series.csv"))

print(f"{out}: {summary['stop_reason']}, {summary['counts']['discharged']} of {summary['counts']['inserted']} discharged, "
      f"flow rate {summary['flow_rate_particles_per_second']} particles/s, fingerprint {summary['fingerprint']}")
t, count = np.asarray(discharge["t"]), np.asarray(discharge["discharged"])
half = np.searchsorted(count, count[-1] / 2)
print(f"half of the discharge after {t[half]:.3f} s; series: {len(series['t'])} rows, "
      f"largest overlap {np.max(series['max_overlap_over_ds']):.3g} d_s")
