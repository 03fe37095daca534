#!/usr/bin/env bash
# sphrun over MPI ranks with self-gravity and solids (issue 22): the same scene on 2-4 ranks
# gives the serial run's snapshots byte for byte and its diagnostics (every column but the
# wall-clock ones): the Evrard collapse (tree code and direct summation), N-body scenes, the
# giant-impact sample's scene, the continuity density, a solid-body impact with strength and
# fracture (each section says more), [fracture] from a file without flaws (drawn at the
# start). runs.sh has the hydro scenes.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${MPIEXEC:?}" "${SRC_DIR:?}"
source "$(dirname "${BASH_SOURCE[0]}")/../support/mpi_script.sh"

# Self-gravity (the tree code over ranks, fetching the leaves each rank's walks open): the
# Evrard collapse (cubic spline softening with its grad-h terms) on 2-4 ranks, with time bins
# and the relative opening criterion on 2 and 4; the giant-impact sample's scene (interface
# density: its sweeps refresh the halos) on a 6000-particle two-body impact on 2 and 3, and
# stopped on 2 ranks and resumed on 3; the continuity density with time bins on 3.
"$ICGEN" evrard --particles 4000 -o evrard.h5 2>/dev/null
evrard=$SRC_DIR/scripts/record-compare.d/evrard.toml
"$SPHRUN" "$evrard" --ic evrard.h5 --out evrard_serial --quiet --set run.t_end=0.4
evrard_bins=(--set run.t_end=0.8 --set self_gravity.relative_criterion=0.005
  --set run.time_bins=true)
"$SPHRUN" "$evrard" --ic evrard.h5 --out evrard_bins_serial --quiet "${evrard_bins[@]}"
for n in 2 3 4; do
  launch $n "$SPHRUN" "$evrard" --ic evrard.h5 --out evrard_$n --quiet --set run.t_end=0.4
  same_run evrard_serial evrard_$n "Evrard on $n ranks"
done
for n in 2 4; do
  launch $n "$SPHRUN" "$evrard" --ic evrard.h5 --out evrard_bins_$n --quiet "${evrard_bins[@]}"
  same_run evrard_bins_serial evrard_bins_$n "Evrard with bins and the relative criterion, $n ranks"
done
# Direct summation (every rank sums its sinks over all sources in the global order), with
# kernel softening and its grad-h terms, on a smaller Evrard cloud.
"$ICGEN" evrard --particles 1000 -o evrard_small.h5 2>/dev/null
direct=(--set self_gravity.mode=direct --set run.t_end=0.2)
"$SPHRUN" "$evrard" --ic evrard_small.h5 --out direct_serial --quiet "${direct[@]}"
for n in 2 3; do
  launch $n "$SPHRUN" "$evrard" --ic evrard_small.h5 --out direct_$n --quiet "${direct[@]}"
  same_run direct_serial direct_$n "Evrard with direct summation on $n ranks"
done
# Gravity alone (an N-body scene: no SPH halos, gravity fetches what its walks open), with
# fixed softening, and with kernel softening and time bins.
printf '%s\n' '[run]' 't_end = 1.0' 'snapshot_every = 0.5' 'checkpoint_every = 0' \
  '[self_gravity]' 'mode = "tree"' 'softening = 0.02' 'gravitational_constant = 1.0' > nbody.toml
"$SPHRUN" nbody.toml --ic evrard.h5 --out nbody_serial --quiet
"$SPHRUN" nbody.toml --ic evrard.h5 --out nbody_bins_serial --quiet \
  --set self_gravity.softening=kernel --set run.time_bins=true
for n in 2 3; do
  launch $n "$SPHRUN" nbody.toml --ic evrard.h5 --out nbody_$n --quiet
  same_run nbody_serial nbody_$n "N-body gravity on $n ranks"
done
launch 2 "$SPHRUN" nbody.toml --ic evrard.h5 --out nbody_bins_2 --quiet \
  --set self_gravity.softening=kernel --set run.time_bins=true
same_run nbody_bins_serial nbody_bins_2 "N-body gravity with kernel softening and bins on 2 ranks"
body=(--mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite --particles 3000)
"$ICGEN" body "${body[@]}" --seed 1 -o target.h5 2>/dev/null
"$ICGEN" body "${body[@]}" --seed 2 -o impactor.h5 2>/dev/null
"$ICGEN" impact --target target.h5 --impactor impactor.h5 --speed 1.2 --speed-unit vesc \
  --angle 45 -o impact.h5 2>/dev/null
impact=$SRC_DIR/samples/giant-impact/scene.toml
impact_set=(--set run.t_end=1200 --set run.snapshot_every=600 --set run.checkpoint_every=0)
"$SPHRUN" "$impact" --ic impact.h5 --out impact_serial --quiet "${impact_set[@]}"
for n in 2 3; do
  launch $n "$SPHRUN" "$impact" --ic impact.h5 --out impact_$n --quiet "${impact_set[@]}"
  same_run impact_serial impact_$n "two-body impact with self-gravity on $n ranks"
done
# The continuity density (evolved, staged over each particle's step) with time bins.
continuity=("${impact_set[@]}" --set hydro.density_estimate=continuity --set run.time_bins=true)
"$SPHRUN" "$impact" --ic impact.h5 --out continuity_serial --quiet "${continuity[@]}"
launch 3 "$SPHRUN" "$impact" --ic impact.h5 --out continuity_3 --quiet "${continuity[@]}"
same_run continuity_serial continuity_3 "continuity density with time bins on 3 ranks"
launch 2 "$SPHRUN" "$impact" --ic impact.h5 --out impact_resumed --quiet "${impact_set[@]}" \
  --set run.max_steps=20 --set run.checkpoint_every=100000
[ -f impact_resumed/checkpoint.h5 ] || fail "no checkpoint of the impact on 2 ranks"
launch 3 "$SPHRUN" "$impact" --resume impact_resumed --quiet --set run.max_steps=0
same_datasets impact_serial/snapshot_0002.h5 impact_resumed/snapshot_0002.h5 \
  "the impact stopped on 2 ranks and resumed on 3"

# Solid bodies: a basalt impactor into a 10 km basalt body ([strength] with the
# correction matrices and stress its passes refresh on the halos, [fracture] with the flaws
# icgen seeds, self-gravity, the continuity density) on 2 and 3 ranks, and with time bins on 3
# (ranks whose own solids all wait still make their matrices for the others).
"$ICGEN" body --radius 10 --layer basalt --particles 2000 --flaws --flaw-seed 11 \
  -o rock.h5 2>/dev/null
"$ICGEN" body --radius 3 --layer basalt --particles 300 --flaws --flaw-seed 2 -o pebble.h5 \
  2>/dev/null
"$ICGEN" impact --target rock.h5 --impactor pebble.h5 --speed 3000 --angle 30 -o rocks.h5 \
  2>/dev/null
printf '%s\n' '[run]' 't_end = 1.0' 'snapshot_every = 0.5' 'checkpoint_every = 0' '[hydro]' \
  'density_estimate = "continuity"' '[artificial_viscosity]' '[self_gravity]' '[strength]' \
  '[fracture]' > solid.toml
"$SPHRUN" solid.toml --ic rocks.h5 --out solid_serial --quiet
for n in 2 3; do
  launch $n "$SPHRUN" solid.toml --ic rocks.h5 --out solid_$n --quiet
  same_run solid_serial solid_$n "strength and fracture on $n ranks"
done
"$SPHRUN" solid.toml --ic rocks.h5 --out solid_bins_serial --quiet --set run.time_bins=true
launch 3 "$SPHRUN" solid.toml --ic rocks.h5 --out solid_bins_3 --quiet --set run.time_bins=true
same_run solid_bins_serial solid_bins_3 "strength and fracture with time bins on 3 ranks"
"${PYTHON:-/usr/bin/python3}" - solid_serial/snapshot_0002.h5 <<'PY'
import sys, h5py, numpy as np
with h5py.File(sys.argv[1]) as f:
    p = f["PartType0"]
    broken = int((p["Damages"][()] > 0.5).sum())
    stress = float(np.abs(p["DeviatoricStresses"][()]).max())
assert broken > 20 and stress > 1e8, f"the solid test does not test: {broken} broken, |S| {stress:g}"
PY

# [fracture] from a file without flaws: each rank draws every particle's flaws as one process
# would and keeps its own, so the run is the serial one; the draw is said once.
"${PYTHON:-/usr/bin/python3}" - rocks.h5 plain.h5 <<'PY'
import sys, shutil, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    for name in ("NumFlaws", "FirstFlawIndices", "ActivationThresholds"):
        del f["PartType0"][name]
PY
"$SPHRUN" solid.toml --ic plain.h5 --out drawn_serial --quiet --set run.t_end=0.5 2> drawn_err.txt
grep -q "drew [0-9]* for 2300 particles" drawn_err.txt || fail "serial draw: $(cat drawn_err.txt)"
for n in 2 3; do
  launch $n "$SPHRUN" solid.toml --ic plain.h5 --out drawn_$n --quiet --set run.t_end=0.5 \
    2> err.txt
  same_run drawn_serial drawn_$n "fracture with flaws drawn at the start on $n ranks"
  [ "$(grep -c 'drew' err.txt)" -eq 1 ] && [ "$(grep 'drew' err.txt)" = "$(cat drawn_err.txt)" ] ||
    fail "the draw on $n ranks said: $(cat err.txt); one process: $(cat drawn_err.txt)"
done
echo "mpi gravity runs: Evrard, N-body, impacts with gravity, strength and fracture over ranks equal the serial runs"
