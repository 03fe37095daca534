#!/usr/bin/env bash
# sphrun over MPI ranks (issue 22): the same scene on 1, 2, 3 and 4 ranks gives the serial
# run's snapshots byte for byte and its diagnostics (every column but the wall-clock ones),
# for the Noh implosion (open boundaries) and the Sedov blast and 3D Sod tube (periodic box:
# halos across its faces), and with time bins with and without the limiter (Sedov, Noh). A
# 2-rank run stopped at step 30 resumes on 3 ranks to the uninterrupted run's last snapshot.
# Numerical trouble on one rank ends all of them with the serial run's message and last
# snapshot. icgen refuses several ranks, and sphrun what it does not yet run over them, with
# one line. The continuity density from a file without densities starts from the serial
# run's kernel sums. Gravity, solids and N-body scenes: gravity_runs.sh.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${MPIEXEC:?}" "${SRC_DIR:?}"
source "$(dirname "${BASH_SOURCE[0]}")/../support/mpi_script.sh"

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
  [ "$(grep -c 'do not support \[self_gravity\] mode = "fmm"' err.txt)" -eq 1 ] ||
  fail "the fmm on 2 ranks: exit $status, $(cat err.txt)"
[ ! -e g ] || fail "a refused run created its output folder"

# The continuity density from a file without densities starts from the kernel sums, which
# over ranks wait for the decomposition and its halos: the serial run's sums.
"$SPHRUN" "$noh" --ic noh.h5 --out continuity_serial --quiet \
  --set hydro.density_estimate=continuity
for n in 2 3; do
  launch $n "$SPHRUN" "$noh" --ic noh.h5 --out continuity_$n --quiet \
    --set hydro.density_estimate=continuity
  same_run continuity_serial continuity_$n "continuity from a file without densities on $n ranks"
done
echo "mpi runs: Noh, Sedov and 3D Sod over ranks equal the serial runs; resumed on 3 ranks"
