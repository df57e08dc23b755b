"""A quick roundness sweep: `sipdem study roundness --preset quick --angles 70 --repeats 1`
(triangle ... decagon and circle, 300 particles each, base angle 70 degrees) run from
Python, and the flow rate plotted against the number of sides. Writes
out/py_quick_roundness/ and flow_vs_sides.png there."""
import sys
import time

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import sipdem

out = sys.argv[1] if len(sys.argv) > 1 else "out/py_quick_roundness"
t0 = time.monotonic()
table = sipdem.study.roundness(preset="quick", angles=[70], repeats=1, out=out, plots=False, quiet=True)
print(f"study: {time.monotonic() - t0:.1f} s wall")

sides = np.asarray(table["sides"])
sides = np.where(sides == 0, 12, sides)  # the circle, drawn right of the decagon
fig, ax = plt.subplots(figsize=(5, 3.5))
for angle in sorted(set(np.asarray(table["base_angle"]))):
    rows = np.asarray(table["base_angle"]) == angle
    order = np.argsort(sides[rows])
    mean = np.asarray(table["flow_rate_particles_per_second_mean"])[rows][order]
    sd = np.nan_to_num(np.asarray(table["flow_rate_particles_per_second_sd"])[rows][order])  # none of one seed
    ax.errorbar(sides[rows][order], mean, yerr=sd, marker="o", capsize=3, label=f"base angle {angle:g} deg")
ax.set_xlabel("sides (12: circle)")
ax.set_ylabel("flow rate (particles/s)")
ax.legend()
fig.tight_layout()
fig.savefig(f"{out}/flow_vs_sides.png", dpi=120)
print(f"plot: {out}/flow_vs_sides.png")
