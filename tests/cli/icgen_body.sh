#!/usr/bin/env bash
# icgen body: a small two-layer body (iron 0.3 + granite) as a SWIFT snapshot: count within 1%
# of the request, total mass = the profile's, unique IDs from 1, materials split at the
# core-mantle boundary, /Parameters recording the profile; standard output; bad input.
set -euo pipefail
: "${ICGEN:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$ICGEN" body --mass 0.107 --layer iron:0.3 --layer granite --particles 2000 --seed 3 \
  -o "$work/body.h5" 2>"$work/err" || fail "icgen body: $(cat "$work/err")"
grep -q "^icgen: body: " "$work/err" || fail "no summary: $(cat "$work/err")"
"$ICGEN" profile --mass 0.107 --layer iron:0.3 --layer granite --summary "$work/prof.json" \
  -o "$work/prof.csv" 2>/dev/null

"$PYTHON" - "$work/body.h5" "$work/prof.json" <<'PY'
import json, sys
import h5py, numpy as np
s = json.load(open(sys.argv[2]))
with h5py.File(sys.argv[1], "r") as f:
    g = f["PartType0"]
    x = g["Coordinates"][:]; m = g["Masses"][:]; ids = g["ParticleIDs"][:]
    mat = g["MaterialIDs"][:]; h = g["SmoothingLengths"][:]; rho = g["Densities"][:]
    u = g["InternalEnergies"][:]; v = g["Velocities"][:]
    par = dict(f["Parameters"].attrs)
n = len(m)
assert abs(n - 2000) <= 20, n
assert abs(m.sum() / s["mass"] - 1) < 1e-12, m.sum() / s["mass"]
assert sorted(ids) == list(range(1, n + 1))
r = np.linalg.norm(x, axis=1)
cmb = s["layer_radii"][0]
assert r[mat == 100].max() < cmb < r[mat == 101].min()
assert set(np.unique(mat)) == {100, 101}
assert r.max() < s["radius"]
assert np.all(v == 0) and np.all(h > 0) and np.all(rho > 0) and np.all(u > 0)
assert np.allclose(h, 1.487 * np.cbrt(m / rho), rtol=1e-12)
val = lambda k: par[k].decode() if isinstance(par[k], bytes) else str(par[k])
assert abs(float(val("body:radius")) / s["radius"] - 1) < 1e-12
assert "iron:0.3" in val("body:layers"), val("body:layers")
assert int(val("body:particles")) == n
PY

# Standard output gives the same body.
"$ICGEN" body --mass 0.107 --layer iron:0.3 --layer granite --particles 2000 --seed 3 -o - \
  2>/dev/null >"$work/stdout.h5"
"$PYTHON" -c "
import h5py, numpy as np
a = h5py.File('$work/body.h5', 'r')['PartType0/Coordinates'][:]
b = h5py.File('$work/stdout.h5', 'r')['PartType0/Coordinates'][:]
assert np.array_equal(a, b)"

# Bad input: exit code, one line naming the option, no output file.
expect_error() {  # code pattern args...
  local code=$1 pattern=$2; shift 2
  set +e
  "$ICGEN" body "$@" -o "$work/bad.h5" 2>"$work/err" >/dev/null
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || fail "exit $rc (want $code) for: $* ($(cat "$work/err"))"
  grep -q -- "$pattern" "$work/err" || fail "message '$(cat "$work/err")' lacks '$pattern'"
  grep -q "^icgen: error: " "$work/err" || fail "message format: $(cat "$work/err")"
  [ ! -e "$work/bad.h5" ] || fail "output left behind for: $*"
}
expect_error 1 "--particles" --mass 0.1 --layer iron:0.3 --layer granite --particles 1
expect_error 1 "--layer.*unknown material" --mass 0.1 --layer unobtainium --particles 100
expect_error 2 "--particles" --mass 0.1 --layer iron
echo "icgen_body: ok"
