#!/usr/bin/env bash
# A strength-regime impact through the sample (issue 21): planetesimal-disruption/run.sh with
# STRENGTH=1 on a 100 m basalt target hit at 3 km/s by a 3 m projectile (Q ~ Q_D* of Benz &
# Asphaug 1999), coarse and short. It must run through the shock and the ejecta (two defects
# it found: rubble kept the shear modulus in its signal speed, c_L = 3200 km/s at rho = 3e-3
# kg/m^3, taking the step to 1e-7 s; the continuity density of expanding ejecta was kicked
# below 0), conserve energy, damage the target near the impact and leave a largest fragment.
set -euo pipefail
: "${SRC_DIR:?}" "${ICGEN:?}" "${SPHRUN:?}" "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
export BUILD_DIR=$(dirname "$(dirname "$SPHRUN")")
STRENGTH=1 TARGET_KM=0.1 PROJECTILE_KM=0.003 PARTICLES=500 T_END=0.2 OUT="$work/out" \
  bash "$SRC_DIR/samples/planetesimal-disruption/run.sh" > out.txt 2> err.txt \
  || { tail -n 20 err.txt; exit 1; }
grep -F "largest fragment" out.txt || { echo "FAIL: no fragment line"; cat out.txt; exit 1; }
grep -F "steps set by" err.txt
"$PYTHON" - <<'PY'
import glob, re, h5py, numpy as np
err = open("err.txt").read()
energy = float(re.search(r"conservation: energy ([0-9.e+-]+)", err).group(1))
# Measured 7.8e-7 at 500 particles (3e-7 at 2000 over 1.2 s); 1e-4 would show a damage or
# density update that creates or destroys energy.
assert energy < 1e-4, f"energy error {energy}"
frag = float(re.search(r"largest fragment .* = ([0-9.]+) of the mass", open("out.txt").read()).group(1))
assert 0 < frag < 1, frag
last = sorted(glob.glob("out/run/snapshot_*.h5"))[-1]
p = h5py.File(last)["PartType0"]
D, m = p["Damages"][:], p["Masses"][:]
broken = m[D > 0.99].sum() / m.sum()
print(f"strength impact: largest fragment {frag}, broken mass {broken:.3f}, energy {energy:.2g}")
assert 0.01 < broken < 0.99, f"broken mass fraction {broken}"
PY
echo "strength_impact_sample: ok"
