#!/usr/bin/env bash
# icgen impact: a body piped from icgen body (target on standard input) and one from a file,
# set on a collision course: count, unique IDs, centre of mass at the origin and at rest,
# separation and relative velocity as recorded in /Parameters; bad input.
set -euo pipefail
: "${ICGEN:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$ICGEN" body --mass 0.01 --layer iron:0.3 --layer granite --particles 500 -o "$work/imp.h5" \
  2>/dev/null
"$ICGEN" body --mass 0.107 --layer iron:0.3 --layer granite --particles 2000 -o - 2>/dev/null |
  "$ICGEN" impact --target - --impactor "$work/imp.h5" --speed 1.2 --speed-unit vesc \
    --angle 45 -o "$work/ic.h5" 2>"$work/err" || fail "icgen impact: $(cat "$work/err")"
for k in "v_esc = " "v_inf = " "v_c = " "b = " "contact after "; do
  grep -q "^icgen: impact: .*$k" "$work/err" || fail "summary lacks '$k': $(cat "$work/err")"
done

"$PYTHON" - "$work/ic.h5" "$work/imp.h5" <<'PY'
import sys, math
import h5py, numpy as np
with h5py.File(sys.argv[1], "r") as f:
    g = f["PartType0"]
    x = g["Coordinates"][:]; v = g["Velocities"][:]; m = g["Masses"][:]
    ids = g["ParticleIDs"][:]; mat = g["MaterialIDs"][:]
    par = {k: (a.decode() if isinstance(a, bytes) else str(a)) for k, a in f["Parameters"].attrs.items()}
ni = len(h5py.File(sys.argv[2], "r")["PartType0/Masses"])
n = len(m); nt = n - ni
assert abs(nt - 2000) <= 20 and abs(ni - 500) <= 5, (nt, ni)
assert len(np.unique(ids)) == n and ids.min() == 1
assert set(np.unique(mat)) == {100, 101}
M = m.sum()
com = (m[:, None] * x).sum(0) / M; vcom = (m[:, None] * v).sum(0) / M
R0 = float(par["impact:initial_distance"])
assert np.linalg.norm(com) < 1e-9 * R0, com
vi = float(par["impact:v_initial"])
assert np.linalg.norm(vcom) < 1e-9 * vi, vcom
ct = (m[:nt, None] * x[:nt]).sum(0) / m[:nt].sum(); ci = (m[nt:, None] * x[nt:]).sum(0) / m[nt:].sum()
assert abs(np.linalg.norm(ci - ct) / R0 - 1) < 1e-9
rc = float(par["impact:contact_distance"])
assert abs(R0 / rc - 3) < 1e-12
assert abs(float(par["impact:v_c"]) / float(par["impact:v_esc"]) - 1.2) < 1e-12
assert abs(float(par["impact:b"]) - math.sin(math.radians(45))) < 1e-12
assert float(par["impact:contact_time"]) > 0 and float(par["impact:v_inf"]) > 0
PY

# Bad input: exit code, one line naming the option, no output file.
expect_error() {  # code pattern args...
  local code=$1 pattern=$2; shift 2
  set +e
  "$ICGEN" impact "$@" -o "$work/bad.h5" 2>"$work/err" >/dev/null
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || fail "exit $rc (want $code) for: $* ($(cat "$work/err"))"
  grep -q -- "$pattern" "$work/err" || fail "message '$(cat "$work/err")' lacks '$pattern'"
  grep -q "^icgen: error: " "$work/err" || fail "message format: $(cat "$work/err")"
  [ ! -e "$work/bad.h5" ] || fail "output left behind for: $*"
}
B="--target $work/imp.h5 --impactor $work/imp.h5"
# shellcheck disable=SC2086
expect_error 1 "--separation.*apoapsis" $B --speed 0.5 --angle 0 --separation 5
# shellcheck disable=SC2086
expect_error 1 "--angle.*\[0, 90\]" $B --speed 1 --angle 120
# shellcheck disable=SC2086
expect_error 1 "nothere.h5" --target "$work/nothere.h5" --impactor "$work/imp.h5" --speed 1 --angle 0
# shellcheck disable=SC2086
expect_error 1 "--speed: 1e+06 km/s at contact is not below 0.1 c" $B --speed 1e6 --speed-unit kms --angle 0
# A 1D or 2D file is not a body (issue 25, item 9).
"$ICGEN" sod --dimension 1 --particles 100 -o "$work/sod1d.h5" 2>/dev/null
expect_error 1 "--target: /Header Dimension is 1: a body for an impact is three-dimensional" \
  --target "$work/sod1d.h5" --impactor "$work/imp.h5" --speed 1 --angle 0
# shellcheck disable=SC2086
expect_error 2 "--speed-unit" $B --speed 1 --speed-unit mph --angle 0
# shellcheck disable=SC2086
expect_error 2 "excludes" $B --speed 1 --angle 10 --impact-parameter 0.2
echo "icgen_impact: ok"
