#!/usr/bin/env bash
# icgen profile: the command-line contract (PRODUCT.md): CSV header and columns, centre first,
# r non-decreasing, both sides of the density jump, the --summary keys, standard output,
# bad input -> one-line message naming the option and exit code 1 (2 for a command line
# that cannot be parsed), and no output file left behind on error.
set -euo pipefail
: "${ICGEN:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$ICGEN" profile --mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite \
  --surface-pressure 1e5 --surface-temperature 300 --thermal isothermal \
  --summary "$work/prof.json" -o "$work/prof.csv" 2>"$work/err"
[ "$(head -1 "$work/prof.csv")" = "r,m_enc,rho,P,T,u,material_id" ] || fail "CSV header"

"$PYTHON" - "$work/prof.csv" "$work/prof.json" <<'PY'
import json, sys
import numpy as np
rows = [l.strip().split(",") for l in open(sys.argv[1]).readlines()[1:]]
d = np.array([[float(x) for x in r] for r in rows])
s = json.load(open(sys.argv[2]))
r, m, rho, P, T, u, mat = d.T
assert 300 <= len(d) <= 5000, len(d)
assert r[0] == 0 and m[0] == 0, "centre first"
assert np.all(np.diff(r) >= 0), "r non-decreasing"
assert np.all(np.diff(m) >= 0), "m_enc non-decreasing"
jumps = np.nonzero(np.diff(mat))[0]
assert len(jumps) == 1, jumps
j = jumps[0]
assert r[j] == r[j + 1] and P[j] == P[j + 1] and T[j] == T[j + 1], "both sides of the jump"
assert mat[j] == 100 and mat[j + 1] == 101 and rho[j] > rho[j + 1]
# At least 10 significant digits in the table.
digits = len(rows[5][0].replace(".", "").replace("-", "").split("e")[0].lstrip("0"))
assert digits >= 10, rows[5][0]
for k in ["mass", "radius", "layer_radii", "P_center", "rho_center", "T_center",
          "P_boundaries", "moment_of_inertia_factor", "tolerance"]:
    assert k in s, k
assert abs(s["radius"] - r[-1]) <= 1e-9 * r[-1]
assert abs(s["mass"] - m[-1]) <= 1e-9 * m[-1]
assert abs(s["mass"] / 5.9722e24 - 0.107) < 1e-12
assert len(s["layer_radii"]) == 2 and abs(s["layer_radii"][0] / r[j] - 1) < 1e-12
assert abs(s["P_center"] / P[0] - 1) < 1e-12 and abs(s["rho_center"] / rho[0] - 1) < 1e-12
assert s["tolerance"] == 1e-6 and s["centre_mass_residual"] <= 1e-6
assert abs(s["radius"] / 3.3895e6 - 1) < 0.03
PY

# Standard output: absent -o and -o - give the same table as the file.
"$ICGEN" profile --mass 0.107 --layer iron:0.3 --layer granite 2>/dev/null >"$work/stdout.csv"
cmp -s "$work/stdout.csv" "$work/prof.csv" || fail "stdout differs from -o file"
"$ICGEN" profile --mass 0.107 --layer iron:0.3 --layer granite -o - 2>/dev/null | cmp -s - "$work/prof.csv" \
  || fail "-o - differs"

# Radius given: the mass is found (round trip to the root tolerance).
R=$("$PYTHON" -c "import json; print(json.load(open('$work/prof.json'))['radius'])")
"$ICGEN" profile --radius "$R" --radius-unit m --layer iron:0.3 --layer granite \
  --summary "$work/r.json" -o "$work/r.csv" 2>/dev/null
"$PYTHON" -c "
import json; a = json.load(open('$work/prof.json')); b = json.load(open('$work/r.json'))
assert abs(b['mass'] / a['mass'] - 1) < 1e-5, (a['mass'], b['mass'])"

# Per-layer thermal profiles.
"$ICGEN" profile --mass 0.107 --layer iron:0.3:adiabatic --layer granite::power=0.5 \
  --summary "$work/t.json" -o "$work/t.csv" 2>/dev/null
"$PYTHON" -c "
import json; s = json.load(open('$work/t.json'))
assert s['T_center'] > s['T_boundaries'][0] > 300, s"

# A warning (not an error) for a condensed material on its vapour branch: Tillotson water at
# 300 K and 1 bar (u = c_v T beyond E_iv).
"$ICGEN" profile --mass 0.05 --layer water -o "$work/w.csv" 2>"$work/err"
grep -q "^icgen: warning: layer 1 (water)" "$work/err" || fail "no vapour-branch warning: $(cat "$work/err")"

# Bad input: exit code, one line naming the option and the value, no output file.
expect_error() {  # code pattern args...
  local code=$1 pattern=$2; shift 2
  set +e
  "$ICGEN" profile "$@" -o "$work/bad.csv" 2>"$work/err" >/dev/null
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || fail "exit $rc (want $code) for: $* ($(cat "$work/err"))"
  grep -q -- "$pattern" "$work/err" || fail "message '$(cat "$work/err")' lacks '$pattern'"
  grep -q "^icgen: error: " "$work/err" || fail "message format: $(cat "$work/err")"
  [ ! -e "$work/bad.csv" ] || fail "output left behind for: $*"
}
expect_error 1 "--layer.*unknown material 'unobtainium'" --mass 0.1 --layer unobtainium:0.3 --layer granite
expect_error 1 "--layer.*sum to 1.3" --mass 0.1 --layer iron:0.8 --layer granite:0.5
expect_error 1 "--mass.*-1" --mass -1 --layer iron:0.3 --layer granite
expect_error 1 "--thermal.*'power=x'" --mass 0.1 --thermal power=x --layer iron:0.3 --layer granite
expect_error 1 "'hot'" --mass 0.1 --layer iron:0.3:hot --layer granite
expect_error 1 "--surface-pressure" --mass 0.1 --surface-pressure 0 --layer iron
expect_error 2 "--mass-unit" --mass 0.1 --mass-unit lb --layer iron
expect_error 2 "excludes" --mass 0.1 --radius 3000 --layer iron
expect_error 2 "--layer" --mass 0.1
expect_error 2 "mass" --layer iron

# An existing output is not touched by a failed run.
echo keep >"$work/keep.csv"
set +e
"$ICGEN" profile --mass -1 --layer iron -o "$work/keep.csv" 2>/dev/null
set -e
[ "$(cat "$work/keep.csv")" = keep ] || fail "existing output overwritten on error"
echo "icgen_profile: ok"
