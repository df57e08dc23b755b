"""The cost of driving a run from Python: wall time of the default case (a shorter
end_time) with Simulation.run() alone, with a callback every 100 steps that reads the
particle arrays, and as `sipdem run`, alternated, one thread, the median of each.
Usage: python3 bench/python_overhead.py [end_time] [repeats]"""
import json
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import sipdem

end_time = float(sys.argv[1]) if len(sys.argv) > 1 else 0.05
repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
case_path = "examples/hopper_hexagon.toml"
sets = {"simulation.end_time": end_time, "output.frame_interval": 0.0}
case = sipdem.load_case(case_path, overrides=sets)


def python_run(callback):
    t0 = time.perf_counter()  # from the pour, as the CLI's wall_seconds
    sim = sipdem.Simulation(case, threads=1)
    if callback:
        sim.add_callback(lambda s: float(np.mean(s.particles.y)), every=100)
    sim.run()
    return time.perf_counter() - t0, sim.fingerprint, sim.steps


def cli_run():
    with tempfile.TemporaryDirectory() as out:
        argv = [sipdem.study.executable(), "run", case_path, "--out", out, "--threads", "1", "--force"]
        for k, v in sets.items():
            argv += ["--set", f"{k}={v}"]
        subprocess.run(argv, check=True, capture_output=True)
        with open(f"{out}/summary.json") as f:
            s = json.load(f)
        return s["wall_seconds"], s["fingerprint"], s["steps"]


times = {"cli": [], "python": [], "python+callback": []}
prints = set()
for _ in range(repeats):
    for name, f in (("cli", cli_run), ("python", lambda: python_run(False)),
                    ("python+callback", lambda: python_run(True))):
        wall, fp, steps = f()
        times[name].append(wall)
        prints.add((fp, steps))
assert len(prints) == 1, prints
base = statistics.median(times["python"])
print(f"end_time {end_time} s, {prints.pop()[1]} steps, {repeats} repeats, medians:")
for name, ts in times.items():
    m = statistics.median(ts)
    print(f"  {name:16s} {m:8.2f} s  ({m / base:.4f} x python)  {', '.join(f'{t:.2f}' for t in ts)}")
