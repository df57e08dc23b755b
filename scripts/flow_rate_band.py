#!/usr/bin/env python3
"""Flow-rate band of a case over seeds: runs `sipdem run CASE --set simulation.seed=S` for
seeds 1..N on one thread and prints the mean, the standard deviation and mean +- 3 SD of
summary.json's flow_rate_particles_per_second, the band the end-to-end tests hold to.

usage: scripts/flow_rate_band.py SIPDEM CASE SEEDS [--set KEY=VALUE ...]
"""
import json
import statistics
import subprocess
import sys
import tempfile


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    sipdem, case, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3])
    extra = sys.argv[4:]
    rates = []
    with tempfile.TemporaryDirectory() as out:
        for seed in range(1, seeds + 1):
            subprocess.run([sipdem, "run", case, "--out", out, "--force", "--threads", "1",
                            "--set", "output.frame_interval=0", "--set", f"simulation.seed={seed}", *extra],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            with open(f"{out}/summary.json") as f:
                rates.append(json.load(f)["flow_rate_particles_per_second"])
            print(f"seed {seed}: {rates[-1]:.1f} particles/s", flush=True)
    mean, sd = statistics.mean(rates), statistics.stdev(rates)
    print(f"mean {mean:.1f}, sd {sd:.1f} particles/s over {seeds} seeds; band {mean - 3 * sd:.1f} .. {mean + 3 * sd:.1f}")


if __name__ == "__main__":
    main()
