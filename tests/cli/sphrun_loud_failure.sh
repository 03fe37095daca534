#!/usr/bin/env bash
# Numerical trouble is loud: a time step below the floor (here forced with run.dt_min) stops
# the run with exit 1 and one message naming the particle, the step and the time, after
# writing a last snapshot that the message names.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$ICGEN" sod --dimension 1 --particles 200 -o ic.h5 2>/dev/null
cat > scene.toml <<'TOML'
[run]
t_end = 0.1
dimension = 1
checkpoint_every = 0
[box]
periodic = [2.0, 0, 0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
[artificial_viscosity]
[materials.0]
gamma = 1.4
TOML
set +e
"$SPHRUN" scene.toml --ic ic.h5 --out run --set run.dt_min=0.05 --quiet 2> err.txt
rc=$?
set -e
msg=$(cat err.txt)
[ "$rc" -eq 1 ] || { echo "FAIL: exit $rc: $msg"; exit 1; }
for part in "numerical trouble" "time step collapsed" "below the floor" "at step 0" "t = 0 s" \
            "limiting particle ID" "last state written to run/snapshot_0001.h5"; do
  grep -qF -- "$part" err.txt || { echo "FAIL: message lacks '$part': $msg"; exit 1; }
done
[ "$(wc -l < err.txt)" -eq 1 ] || { echo "FAIL: not one line: $msg"; exit 1; }
"$PYTHON" -c "import h5py; n = h5py.File('ic.h5')['PartType0/Coordinates'].shape[0]; assert h5py.File('run/snapshot_0001.h5')['PartType0/Coordinates'].shape[0] == n" \
  || { echo "FAIL: last snapshot unreadable"; exit 1; }
echo "sphrun_loud_failure: ok"
