#!/usr/bin/env bash
# samples/giant-impact/run.sh (the main job) end to end at a tiny size, then resumed:
#  1. 150 particles per body, 0.3 t_dyn of settling, the run to T_END = 600 s (before contact,
#     ~3100 s): remnants.tsv, disk.tsv, run.pvd and impact.png exist, the last snapshot is at 600 s and
#     holds both bodies' particles with unique IDs;
#  2. RESUME=1 with T_END = 1200 s: the bodies and the set-up are kept (ic.h5 not rewritten,
#     "resuming" said for it and for the checkpoint), and the run continues from its 600 s
#     checkpoint to 1200 s with the same particles;
#  3. RESUME=1 with another PARTICLES: refused with a message naming the knob and both values,
#     non-zero exit, nothing rewritten;
#  4. the outcome at the sample's default set-up (1.2 v_esc, 45 degrees, RELAX_TIME 5, T_END
#     14400 s) at 1000 particles per body (~30 s): a hit-and-run, as at 2000-8000 particles
#     (README: 0.50/0.50 at 5000). Asserted: at least two remnants; the two largest each hold
#     0.45-0.55 of the mass; and their two-body energy (1/2) mu v^2 - G M1 M2 / d is positive
#     (not bound to each other: not a merger in the making). The band: equal masses give
#     M_lr/M_tot = (1 + xi)/2 with the accretion efficiency xi = (M_lr - M_target)/M_impactor,
#     and a hit-and-run accretes or loses little, |xi| < 0.1 (Asphaug 2010, Chem. Erde 70, 199;
#     Leinhardt & Stewart 2012 take xi ~ 0 in the graze regime); a merger gives 1 and one
#     remnant, a partial accretion > 0.55. Measured at 1000: 0.502 and 0.4975, energy ratio
#     (1/2) v^2 d / (G M) = 1.20.
set -euo pipefail
source "${SRC_DIR:?}/tests/support/sample_env.sh"
PYTHON=${PYTHON:-/usr/bin/python3}
fail() { echo "FAIL: $*" >&2; exit 1; }
run() {
  PARTICLES=150 RELAX_TIME=0.3 OUT="$work/out" "$@" bash "$SRC_DIR/samples/giant-impact/run.sh" \
    > "$work/stdout.txt" 2> "$work/stderr.txt" || { cat "$work/stderr.txt" >&2; exit 1; }
}
run env T_END=600
for f in target.h5 ic.h5 run/checkpoint.h5 remnants.tsv disk.tsv run.pvd impact.png; do
  [ -s "$work/out/$f" ] || fail "missing $f after the first run"
done
check() {  # expected time of the last snapshot
  "$PYTHON" - "$work/out" "$1" <<'EOF'
import glob
import sys

import h5py
import numpy as np

out, expected = sys.argv[1], float(sys.argv[2])
last = sorted(glob.glob(out + "/run/snapshot_*.h5"))[-1]
with h5py.File(last, "r") as f:
    t = float(np.atleast_1d(f["Header"].attrs["Time"])[0])
    ids = f["PartType0/ParticleIDs"][:]
with h5py.File(out + "/ic.h5", "r") as f:
    n_ic = len(f["PartType0/ParticleIDs"][:])
assert abs(t - expected) < 1e-6 * expected, f"last snapshot at t = {t}, expected {expected}"
assert len(ids) == n_ic, f"{len(ids)} particles in the last snapshot, {n_ic} in the IC"
assert len(np.unique(ids)) == len(ids), "particle IDs not unique"
print(f"giant-impact sample: last snapshot {last.split('/')[-1]} at t = {t:g} s, {len(ids)} particles")
EOF
}
check 600
ic_stamp=$(stat -c %Y.%s "$work/out/ic.h5")
sleep 1
run env T_END=1200 RESUME=1
grep -q "resuming: keeping $work/out/ic.h5" "$work/stderr.txt" || fail "the set-up was not kept"
grep -q "resuming: keeping $work/out/run/checkpoint.h5" "$work/stderr.txt" ||
  fail "the run did not resume from its checkpoint"
[ "$(stat -c %Y.%s "$work/out/ic.h5")" = "$ic_stamp" ] || fail "ic.h5 was rewritten on resume"
check 1200
stamps() { stat -c %Y.%s "$work/out/ic.h5" "$work/out/run/checkpoint.h5"; }
before=$(stamps)
if PARTICLES=160 RELAX_TIME=0.3 OUT="$work/out" T_END=1800 RESUME=1 \
  bash "$SRC_DIR/samples/giant-impact/run.sh" > "$work/stdout.txt" 2> "$work/stderr.txt"; then
  fail "RESUME=1 with another PARTICLES was accepted"
fi
grep -q "PARTICLES=150 .*PARTICLES is now 160" "$work/stderr.txt" ||
  { cat "$work/stderr.txt" >&2; fail "the refusal does not name PARTICLES and both values"; }
[ "$(stamps)" = "$before" ] || fail "a refused resume rewrote the set-up or the checkpoint"
echo "giant-impact sample: a resume with other knobs refused"
PARTICLES=1000 OUT="$work/outcome" bash "$SRC_DIR/samples/giant-impact/run.sh" \
  > "$work/stdout.txt" 2> "$work/stderr.txt" || { cat "$work/stderr.txt" >&2; exit 1; }
"$PYTHON" - "$work/outcome/remnants.tsv" <<'EOF'
import sys

import numpy as np

G = 6.67430e-11  # CODATA 2018, as the library
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])]
head, rows = rows[0], rows[1:]
col = {k: i for i, k in enumerate(head)}
if len(rows) < 2:
    sys.exit(f"{len(rows)} remnant(s): expected a hit-and-run with two")
f = [float(r[col["mass_fraction"]]) for r in rows[:2]]
m = [float(r[col["mass"]]) for r in rows[:2]]
x = [np.array([float(r[col[k]]) for k in ("x", "y", "z")]) for r in rows[:2]]
v = [np.array([float(r[col[k]]) for k in ("vx", "vy", "vz")]) for r in rows[:2]]
d, dv = np.linalg.norm(x[0] - x[1]), np.linalg.norm(v[0] - v[1])
ratio = 0.5 * dv**2 * d / (G * (m[0] + m[1]))  # > 1: two-body energy positive
print(f"giant-impact sample at 1000 per body: remnants {f[0]:.4f} and {f[1]:.4f} of the mass, "
      f"{d / 1e3:.0f} km apart at {dv:.0f} m/s, (1/2) v^2 d / (G M) = {ratio:.2f}")
if not all(0.45 <= x <= 0.55 for x in f):
    sys.exit(f"the two largest remnants hold {f}: not 0.45-0.55 each (a hit-and-run of equal bodies)")
if not ratio > 1:
    sys.exit(f"the two remnants are bound to each other ((1/2) v^2 d / (G M) = {ratio:.3f})")
EOF
