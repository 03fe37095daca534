#!/usr/bin/env bash
# [strength] from the command line (issue 21): a 10 km basalt body run without [strength] is
# told that strength matters (its central lithostatic pressure, ~1e5 times below basalt's
# yield strength); with [strength] and the continuity density it runs, its snapshots carry
# the 6-component DeviatoricStresses and `analyze vtk` exports them; under its own gravity it
# stays still for 10 sound-crossing times; a solid material without a yield strength is
# refused with a message naming the material and the key.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$ICGEN" body --radius 10 --layer basalt --particles 500 -o body.h5 2>/dev/null
cat > fluid.toml <<'TOML'
[run]
t_end = 2.0
checkpoint_every = 0
[hydro]
[artificial_viscosity]
[self_gravity]
TOML
"$SPHRUN" fluid.toml --ic body.h5 --out fluid 2> fluid.txt || { cat fluid.txt; exit 1; }
grep -qF "no [strength] although it matters here" fluid.txt \
  || { echo "FAIL: no strength advice: $(cat fluid.txt)"; exit 1; }
cat > solid.toml <<'TOML'
[run]
t_end = 2.0
checkpoint_every = 0
[hydro]
density_estimate = "continuity"
[artificial_viscosity]
[self_gravity]
[strength]
TOML
"$SPHRUN" solid.toml --ic body.h5 --out solid 2> solid.txt || { cat solid.txt; exit 1; }
if grep -qF "no [strength]" solid.txt; then echo "FAIL: advice with [strength] on"; exit 1; fi
grep -qF "strength" solid.txt || { echo "FAIL: effects line lacks strength: $(cat solid.txt)"; exit 1; }
"$PYTHON" - <<'PY'
import h5py, glob
last = sorted(glob.glob("solid/snapshot_*.h5"))[-1]
with h5py.File(last) as f:
    s = f["PartType0/DeviatoricStresses"]
    assert s.shape == (f["PartType0/Coordinates"].shape[0], 6), s.shape
    assert abs(s[:]).max() > 0, "no stress in a self-gravitating body"
    assert "PlasticStrains" in f["PartType0"], "no PlasticStrains"
PY
mkdir vtk
"$ANALYZE" vtk solid -o vtk/run.pvd 2>/dev/null
grep -qa 'Name="DeviatoricStresses" NumberOfComponents="6"' vtk/run_0001.vtu \
  || { echo "FAIL: vtk lacks the stress tensor"; exit 1; }
# Stability over a long quiet run: the 10 km basalt body under its own gravity, with strength,
# for 10 sound-crossing times (2R/c_L = 4.4 s each). It starts from icgen's hydrostatic state
# (not an elastic equilibrium) and rings; measured: RMS speed <= 0.011 m/s (9e-4 of v_esc =
# 12 m/s), sqrt(3 J2) <= 1.5e5 Pa (the lithostatic scale rho g R ~ 2e5 Pa, 4e-5 of Y), energy
# 3e-11 over 468 steps. Bounds: RMS speed below 1% of v_esc (the relax criterion's), stress
# below 1e-3 of Y (a growing mode would reach the yield strength), energy 1e-6 (no shock).
"$ICGEN" body --radius 10 --layer basalt --particles 1000 -o body1k.h5 2>/dev/null
"$SPHRUN" solid.toml --ic body1k.h5 --out rest --set run.t_end=44.0 --set run.snapshot_every=11.0 \
  2> rest.txt || { cat rest.txt; exit 1; }
"$PYTHON" - <<'PY'
import glob, re, h5py, numpy as np
G = 6.674e-11
energy = float(re.search(r"conservation: energy ([0-9.e+-]+)", open("rest.txt").read()).group(1))
assert energy < 1e-6, f"energy error {energy}"
for name in sorted(glob.glob("rest/snapshot_*.h5")):
    with h5py.File(name) as f:
        p = f["PartType0"]
        m, x, v, S = p["Masses"][:], p["Coordinates"][:], p["Velocities"][:], p["DeviatoricStresses"][:]
        r = np.sqrt(((x - np.average(x, axis=0, weights=m)) ** 2).sum(1)).max()
        v_esc = np.sqrt(2 * G * m.sum() / r)
        rms = np.sqrt(np.average((v ** 2).sum(1), weights=m))
        j2 = 0.5 * (S[:, :3] ** 2).sum(1) + (S[:, 3:] ** 2).sum(1)
        assert rms < 0.01 * v_esc, f"{name}: RMS speed {rms} m/s, v_esc {v_esc}"
        assert np.sqrt(3 * j2).max() < 3.5e6, f"{name}: stress {np.sqrt(3 * j2).max()} Pa"
PY
# refused OUT FRAGMENT... -- COMMAND...: the command fails, and OUT (its standard error)
# holds every fragment.
refused() {
  local out=$1; shift
  local parts=()
  while [ "$1" != "--" ]; do parts+=("$1"); shift; done
  shift
  set +e
  "$@" 2> "$out"
  local rc=$?
  set -e
  [ "$rc" -ne 0 ] || { echo "FAIL: ran: $*"; exit 1; }
  for part in "${parts[@]}"; do
    grep -qF -- "$part" "$out" || { echo "FAIL: message lacks '$part': $(cat "$out")"; exit 1; }
  done
}
# A solid parameter must be a finite number: nan is refused naming the material and key.
refused bad.txt "[materials.103]" "key 'yield_strength': expected a finite number" -- \
  "$SPHRUN" solid.toml --ic body.h5 --out bad --set materials.103.yield_strength=nan
# A solid without the parameters of the scene's yield model (iron has no Collins et al. set):
# refused, naming the material and the keys it lacks.
"$ICGEN" body --radius 10 --layer iron --particles 200 -o iron.h5 2>/dev/null
refused bad2.txt "material 100 (iron)" "cohesion_intact" -- \
  "$SPHRUN" solid.toml --ic iron.h5 --out bad2 --set 'strength.yield_model="collins"'
echo "strength_scene: ok"
