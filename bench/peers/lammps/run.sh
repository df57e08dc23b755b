#!/usr/bin/env bash
# Side-by-side benchmark of sipdem and LAMMPS on the same rigid hopper state, one thread
# each; prints both codes' sub-sphere-steps per second, their ratio, and figures of the
# state after the run from both codes. See README.md next to this script.
#
#   bench/peers/lammps/run.sh [STEPS]      (default 2000; run from the repository root)
#
# Environment: SIPDEM (default ./build/sipdem), LMP (default lmp), WARMUP (filling
# steps before the timed window, default 16000 as in `sipdem bench`), KEEP=DIR to keep
# the generated files and the LAMMPS log in DIR.
set -euo pipefail

steps=${1:-2000}
warmup=${WARMUP:-16000}
sipdem=${SIPDEM:-./build/sipdem}
lmp=${LMP:-lmp}
here=$(cd "$(dirname "$0")" && pwd)

if ! command -v "$lmp" >/dev/null 2>&1; then
  echo "error: '$lmp' not found. Install LAMMPS (Debian 12: apt-get install -y lammps, version 20220106)" \
       "or point LMP at an lmp binary with the GRANULAR and RIGID packages." >&2
  exit 2
fi
if [ ! -x "$sipdem" ]; then
  echo "error: sipdem binary '$sipdem' not found; build it (cmake --build build) or set SIPDEM." >&2
  exit 2
fi
if [ $((steps % 10)) -ne 0 ] || [ "$steps" -le 0 ]; then
  echo "error: STEPS must be a positive multiple of 10 (both codes sample the contacts 10 times)." >&2
  exit 2
fi

if [ -n "${KEEP:-}" ]; then
  work=$KEEP
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi

# One thread everywhere: OpenMP in both codes, one MPI rank for LAMMPS.
export OMP_NUM_THREADS=1

echo "== sipdem: export the state after $warmup filling steps"
"$sipdem" bench --lammps-data "$work/hopper.data" --warmup "$warmup" --steps "$steps"

echo "== LAMMPS: $steps steps"
"$lmp" -nocite -screen none -log "$work/log.lammps" -var case "$work/hopper.data" -var steps "$steps" \
  -in "$here/hopper.in"

echo "== sipdem: bench --case rigid:2000:1, $steps timed steps"
"$sipdem" bench --case rigid:2000:1 --warmup "$warmup" --steps "$steps" > "$work/sipdem.json"

python3 - "$work/log.lammps" "$work/sipdem.json" "$work/hopper.data.check.json" <<'EOF'
import json, re, sys

log = open(sys.argv[1]).read().splitlines()
bench = json.loads(open(sys.argv[2]).read())
ref = json.load(open(sys.argv[3]))

loop = next(l for l in log if l.startswith("Loop time of"))
m = re.match(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms", loop)
lmp_wall, lmp_procs, lmp_steps, lmp_atoms = float(m[1]), int(m[2]), int(m[3]), int(m[4])
head = next(i for i, l in enumerate(log) if l.split()[:2] == ["Step", "v_contacts"])
rows = []
for l in log[head + 1:]:
    f = l.split()
    if not f or not f[0].isdigit():
        break
    rows.append([float(x) for x in f])
lmp_builds = int(next(l for l in log if l.startswith("Neighbor list builds")).split()[-1])
sanity = next(l for l in log if l.startswith("SANITY")).split()
lmp_end = dict(zip(sanity[1::2], map(float, sanity[2::2])))

lmp_rate = lmp_atoms * lmp_steps / lmp_wall
sip_rate = bench["subsphere_steps_per_second"]
print()
print(f"state: {ref['bodies']} hexagons, {ref['subspheres']} sub-discs, after {ref['warmup']} filling steps "
      f"(drag {'on' if ref['drag_on'] else 'off'}), {lmp_steps} steps, 1 thread each")
print(f"sipdem  {sip_rate:12.4g} sub-sphere-steps/s  ({bench['wall_seconds']:.2f} s, "
      f"{bench['neighbor_rebuilds']} neighbour rebuilds)")
print(f"LAMMPS  {lmp_rate:12.4g} sub-sphere-steps/s  ({lmp_wall:.2f} s Loop time, {lmp_procs} proc, "
      f"{lmp_builds} neighbour rebuilds)")
print(f"ratio sipdem / LAMMPS: {sip_rate / lmp_rate:.2f}")
print()
print("sanity (same start state, same steps):")
print(f"  {'':34} {'sipdem':>14} {'LAMMPS':>14}")
print(f"  {'touching pairs at the start':34} {ref['start']['contacts']:>14} {rows[0][1]:>14.0f}")
print(f"  {'touching pairs, mean of 10 samples':34} {ref['mean_over_run']['contacts']:>14.1f} "
      f"{sum(r[1] for r in rows[1:]) / len(rows[1:]):>14.1f}")
print(f"  {'  (bench --case contacts_per_step)':34} {bench['contacts_per_step']:>14.1f}")
for key, label, scale in [("ke_translational", "translational KE at the end, mJ", 1e3),
                          ("ke_rotational", "rotational KE at the end, mJ", 1e3),
                          ("mean_y", "mean body height at the end, mm", 1e3)]:
    print(f"  {label:34} {ref['end'][key] * scale:>14.7g} {lmp_end[key] * scale:>14.7g}")
print(f"  {'translational KE at the start, mJ':34} {ref['start']['ke_translational'] * 1e3:>14.6g} "
      f"{rows[0][2] * 1e3:>14.6g}")
print(f"  {'mean body height at the start, mm':34} {ref['start']['mean_y'] * 1e3:>14.6g} {rows[0][4] * 1e3:>14.7g}")
EOF
