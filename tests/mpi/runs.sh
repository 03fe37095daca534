#!/usr/bin/env bash
# sphrun over MPI ranks (issue 22): the same scene on 1, 2, 3 and 4 ranks gives the serial
# run's snapshots byte for byte and its diagnostics (every column but the wall-clock ones),
# for the Noh implosion (open boundaries) and the Sedov blast and 3D Sod tube (periodic box:
# halos across its faces), and with time bins with and without the limiter (Sedov, Noh). A 2-rank run stopped at step 30 resumes on 3 ranks to the
# uninterrupted run's last snapshot. Numerical trouble on one rank ends all of them with the
# serial run's message and last snapshot. Self-gravity: the Evrard collapse and a two-body
# impact (below). icgen refuses several ranks, and sphrun what it does
# not yet run over them, with one line.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${MPIEXEC:?}" "${SRC_DIR:?}"
source "$(dirname "${BASH_SOURCE[0]}")/../support/mpi_script.sh"

same_datasets() {  # same_datasets SNAPSHOT SNAPSHOT LABEL: every particle dataset equal
  "${PYTHON:-/usr/bin/python3}" - "$1" "$2" "$3" <<'PY' || fail "$3: datasets differ"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
bad = [k for k in a["PartType0"] if not np.array_equal(a["PartType0"][k][()], b["PartType0"][k][()])]
assert not bad, "%s: datasets differ: %s" % (sys.argv[3], bad)
PY
}

same_run() {  # same_run REFERENCE_DIR RUN_DIR LABEL
  local f
  for f in "$1"/snapshot_*.h5; do
    cmp -s "$f" "$2/$(basename "$f")" || fail "$3: $(basename "$f") differs from the serial run's"
  done
  # Physics columns (step .. L_z) and p_scale, active; not wall time, updates/s, phase times.
  cmp -s <(cut -f1-13,25- "$1/diagnostics.tsv") <(cut -f1-13,25- "$2/diagnostics.tsv") ||
    fail "$3: diagnostics differ from the serial run's"
}

"$ICGEN" noh --particles 4000 -o noh.h5 2>/dev/null
"$ICGEN" sedov --particles 4096 -o sedov.h5 2>/dev/null
"$ICGEN" sod --dimension 3 --particles 15552 --gamma 1.6666666666666667 -o sod.h5 2>/dev/null
noh=$SRC_DIR/scripts/record-compare.d/noh.toml
sedov=$SRC_DIR/samples/sedov/scene.toml
sod=$SRC_DIR/samples/sod/scene3d.toml
"$SPHRUN" "$noh" --ic noh.h5 --out noh_serial --quiet
"$SPHRUN" "$sedov" --ic sedov.h5 --out sedov_serial --quiet
"$SPHRUN" "$sod" --ic sod.h5 --out sod_serial --quiet --set run.t_end=0.1
for n in 1 2 3 4; do
  launch $n "$SPHRUN" "$noh" --ic noh.h5 --out noh_$n --quiet
  same_run noh_serial noh_$n "Noh on $n ranks"
  launch $n "$SPHRUN" "$sedov" --ic sedov.h5 --out sedov_$n --quiet
  same_run sedov_serial sedov_$n "Sedov on $n ranks"
done
for n in 2 3; do
  launch $n "$SPHRUN" "$sod" --ic sod.h5 --out sod_$n --quiet --set run.t_end=0.1
  same_run sod_serial sod_$n "3D Sod on $n ranks"
done

# Time bins (each particle its own power-of-two step), with the time-step limiter (its limits
# and wake-ups reach across ranks) and without.
for limiter in true false; do
  bins=(--set run.time_bins=true --set run.time_step_limiter=$limiter)
  "$SPHRUN" "$sedov" --ic sedov.h5 --out sedov_bins_serial --quiet --overwrite "${bins[@]}"
  "$SPHRUN" "$noh" --ic noh.h5 --out noh_bins_serial --quiet --overwrite "${bins[@]}"
  for n in 2 3; do
    launch $n "$SPHRUN" "$sedov" --ic sedov.h5 --out sedov_bins_$n --quiet --overwrite "${bins[@]}"
    same_run sedov_bins_serial sedov_bins_$n "Sedov with time bins (limiter $limiter) on $n ranks"
    launch $n "$SPHRUN" "$noh" --ic noh.h5 --out noh_bins_$n --quiet --overwrite "${bins[@]}"
    same_run noh_bins_serial noh_bins_$n "Noh with time bins (limiter $limiter) on $n ranks"
  done
done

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

# Stopped on 2 ranks, resumed on 3.
launch 2 "$SPHRUN" "$noh" --ic noh.h5 --out resumed --quiet --set run.max_steps=30 \
  --set run.checkpoint_every=1000
[ -f resumed/checkpoint.h5 ] || fail "no checkpoint after 30 steps on 2 ranks"
launch 3 "$SPHRUN" "$noh" --resume resumed --quiet --set run.max_steps=0
last=$(cd noh_serial && ls snapshot_*.h5 | tail -1)
same_datasets noh_serial/$last resumed/$last "Noh stopped on 2 ranks and resumed on 3"

# Trouble on one rank ends every rank, with the serial run's message, after the last snapshot:
# a particle at the far corner (the last rank's) with u = 1e305 makes forces infinite.
"${PYTHON:-/usr/bin/python3}" - noh.h5 bad.h5 <<'PY'
import sys, shutil, h5py, numpy as np
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    g = f["PartType0"]
    x = g["Coordinates"][()]
    u = g["InternalEnergies"][()]
    u[int(np.argmax(x.sum(axis=1)))] = 1e305
    g["InternalEnergies"][...] = u
PY
status=0
"$SPHRUN" "$noh" --ic bad.h5 --out bad_serial --quiet 2> serial_err.txt || status=$?
[ "$status" -eq 1 ] || fail "the damaged run exited $status on one process"
for n in 2 3; do
  status=0
  launch $n "$SPHRUN" "$noh" --ic bad.h5 --out bad_$n --quiet 2> err_$n.txt || status=$?
  [ "$status" -eq 1 ] || fail "the damaged run exited $status on $n ranks"
  [ "$(grep -c 'numerical trouble' err_$n.txt)" -eq 1 ] || fail "$n ranks: $(cat err_$n.txt)"
  [ "$(grep 'numerical trouble' err_$n.txt | sed "s/bad_$n/DIR/")" = \
    "$(grep 'numerical trouble' serial_err.txt | sed "s/bad_serial/DIR/")" ] ||
    fail "$n ranks said: $(grep 'numerical trouble' err_$n.txt); one process: $(cat serial_err.txt)"
  cmp -s bad_serial/snapshot_0000.h5 bad_$n/snapshot_0000.h5 ||
    fail "$n ranks: the last snapshot differs from the serial run's"
done

# Bad input in one rank's share of the file: every rank stops with the serial run's message,
# which names the file's row.
"${PYTHON:-/usr/bin/python3}" - noh.h5 fast.h5 <<'PY'
import sys, shutil, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    v = f["PartType0/Velocities"][()]
    v[len(v) - 3, 0] = 4e8
    f["PartType0/Velocities"][...] = v
PY
status=0
"$SPHRUN" "$noh" --ic fast.h5 --out fast_serial --quiet 2> serial_err.txt || status=$?
[ "$status" -eq 1 ] && grep -q "Velocities entry [0-9]*: speed 4e+08" serial_err.txt ||
  fail "the fast particle on one process: exit $status, $(cat serial_err.txt)"
status=0
launch 3 "$SPHRUN" "$noh" --ic fast.h5 --out fast_3 --quiet 2> err_3.txt || status=$?
[ "$status" -eq 1 ] && [ "$(grep -c 'error' err_3.txt)" -eq 1 ] &&
  [ "$(grep 'error' err_3.txt)" = "$(cat serial_err.txt)" ] ||
  fail "the fast particle on 3 ranks: exit $status, $(cat err_3.txt)"

# Only sphrun runs over ranks; what it does not support yet is refused in one line.
status=0
launch 2 "$ICGEN" profile --mass 0.1 --layer granite > /dev/null 2> err.txt || status=$?
[ "$status" -ne 0 ] && [ "$(grep -c 'icgen runs as one process' err.txt)" -eq 1 ] ||
  fail "icgen on 2 ranks: exit $status, $(cat err.txt)"
printf '[run]\nt_end = 0.1\n[hydro]\n[self_gravity]\nmode = "fmm"\n' > gravity.toml
status=0
launch 2 "$SPHRUN" gravity.toml --ic noh.h5 --out g > /dev/null 2> err.txt || status=$?
[ "$status" -ne 0 ] &&
  [ "$(grep -c 'do not support \[self_gravity\] mode other than "tree"' err.txt)" -eq 1 ] ||
  fail "the fmm on 2 ranks: exit $status, $(cat err.txt)"
[ ! -e g ] || fail "a refused run created its output folder"
"$ICGEN" body --radius 10 --layer basalt --particles 500 -o plain.h5 2>/dev/null
status=0
launch 2 "$SPHRUN" solid.toml --ic plain.h5 --out f > /dev/null 2> err.txt || status=$?
[ "$status" -ne 0 ] && [ "$(grep -c 'fracture\] from initial conditions without flaws' err.txt)" -eq 1 ] ||
  fail "fracture without flaws on 2 ranks: exit $status, $(cat err.txt)"
status=0
launch 2 "$SPHRUN" "$noh" --ic noh.h5 --out c --set hydro.density_estimate=continuity \
  > /dev/null 2> err.txt || status=$?
[ "$status" -ne 0 ] && [ "$(grep -c 'continuity.*without densities' err.txt)" -eq 1 ] ||
  fail "continuity from a file without densities on 2 ranks: exit $status, $(cat err.txt)"
echo "mpi runs: Noh, Sedov, 3D Sod, Evrard, impacts with gravity, strength and fracture over ranks equal the serial runs; resumed on 3 ranks"
