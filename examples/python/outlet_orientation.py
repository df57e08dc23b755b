"""A measure of one's own, sampled by a callback: the mean orientation of the particles in
the outlet region (|x| < D_o, 0 < y < 2 D_o) against time, on the small hopper. For an
n-gon the orientation that matters is the angle modulo 2 pi / n, averaged as the
n-fold order parameter <cos(n phi)>, <sin(n phi)> (1: all alike, 0: random)."""
import sys

import numpy as np

import sipdem

case = sipdem.load_case("examples/small_hopper.toml", overrides={"simulation.end_time": 2.0})
inputs = case.resolved()["inputs"]
n = inputs["particles"]["sides"] or 1
d_o = inputs["hopper"]["orifice"]
sim = sipdem.Simulation(case, threads=int(sys.argv[1]) if len(sys.argv) > 1 else None)
samples = []


def outlet_orientation(s):
    p = s.particles
    near = (np.abs(p.x) < d_o) & (p.y > 0) & (p.y < 2 * d_o)
    if s.phase == "discharge" and near.any():
        z = np.exp(1j * n * p.angle[near]).mean()
        samples.append((s.time - s.t_open, near.sum(), abs(z), np.angle(z) / n))


sim.add_callback(outlet_orientation, interval=0.01)
sim.run(progress=True)
print("t_since_open_s,particles_in_outlet,order,mean_angle_rad")
for row in samples:
    print("{:.3f},{},{:.4f},{:.4f}".format(*row))
