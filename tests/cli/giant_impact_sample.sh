#!/usr/bin/env bash
# samples/giant-impact/run.sh (the main job) end to end at a tiny size, then resumed:
#  1. 150 particles per body, 0.3 t_dyn of settling, the run to T_END = 600 s (before contact,
#     ~3100 s): remnants.tsv, disk.tsv, run.pvd and impact.png exist, the last snapshot is at 600 s and
#     holds both bodies' particles with unique IDs;
#  2. RESUME=1 with T_END = 1200 s: the bodies and the set-up are kept (ic.h5 not rewritten,
#     "resuming" said for it and for the checkpoint), and the run continues from its 600 s
#     checkpoint to 1200 s with the same particles;
#  3. RESUME=1 with another PARTICLES: refused with a message naming the knob and both values,
#     non-zero exit, nothing rewritten.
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
