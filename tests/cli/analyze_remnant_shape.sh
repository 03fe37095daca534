#!/usr/bin/env bash
# analyze remnants' shape columns and --surface (issue 24): the TSV header ends with the shape
# columns in the contract's order, the JSON carries the axes and the alpha surface's area, and
# --surface writes a readable VTK PolyData file with triangles and RemnantID; the clumps
# table's header is unchanged.
set -euo pipefail
: "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# Two lattice balls (radius 3e6 m and 2e6 m, 20 particles across) far apart and receding fast:
# two remnants.
"$PYTHON" - <<'PY'
import numpy as np, h5py
def ball(R, c, vx, mat, d):
    g = np.arange(-R, R + d, d) + 0.3183 * d
    x = np.array(np.meshgrid(g, g, g)).reshape(3, -1).T
    x = x[(x**2).sum(1) <= R * R] + c
    n = len(x); rho = 4000.0
    return x, np.tile([vx, 0, 0], (n, 1)), np.full(n, rho * d**3), np.full(n, 1.487 * d), np.full(n, mat), np.full(n, rho)
a = ball(3e6, 0, -2e4, 400, 3e5); b = ball(2e6, [3e7, 0, 0], 2e4, 401, 2e5)
x, v, m, h, mat, rho = [np.concatenate([a[k], b[k]]) for k in range(6)]
with h5py.File("snap.h5", "w") as f:
    f.create_group("Header").attrs["Time"] = [0.0]
    g = f.create_group("PartType0")
    for k, val in dict(Coordinates=x, Velocities=v, Masses=m, SmoothingLengths=h,
                       InternalEnergies=np.full(len(m), 1e6), ParticleIDs=np.arange(1, len(m) + 1),
                       MaterialIDs=mat.astype(np.int32), Densities=rho).items():
        g[k] = val
PY

"$ANALYZE" remnants snap.h5 --surface shape.vtp > r.tsv 2> r.err || fail "remnants --surface: $(cat r.err)"
head -1 r.tsv | grep -q $'^id\tn_particles\tmass\tmass_fraction\tx\ty\tz\tvx\tvy\tvz\tmass_400\tmass_401\tspin_period\tL_x\tL_y\tL_z\taxis_b_over_a\taxis_c_over_a\tvolume_alpha\tvolume_hull\tradius_equiv\tbulk_density$' \
  || fail "remnants header: $(head -1 r.tsv)"
[ "$(wc -l < r.tsv)" -eq 3 ] || fail "expected 2 remnants"
# The larger ball: radius_equiv within 3% of 3e6 m, bulk density within 10% of 4000 kg/m^3.
"$PYTHON" - <<'PY' || fail "remnant shape values"
import csv
rows = list(csv.DictReader(open("r.tsv"), delimiter="\t"))
r = rows[0]
assert abs(float(r["radius_equiv"]) / 3e6 - 1) < 0.03, r
assert abs(float(r["bulk_density"]) / 4000 - 1) < 0.1, r
assert abs(float(r["axis_b_over_a"]) - 1) < 0.01 and abs(float(r["axis_c_over_a"]) - 1) < 0.01, r
assert float(r["volume_hull"]) >= float(r["volume_alpha"]) * 0.99, r
PY
"$PYTHON" - <<'PY' || fail "shape.vtp"
import xml.etree.ElementTree as ET
root = ET.parse("shape.vtp").getroot()
assert root.get("type") == "PolyData", root.attrib
pieces = root.findall("./PolyData/Piece")
assert pieces and int(pieces[0].get("NumberOfPolys")) > 0, [p.attrib for p in pieces]
names = [a.get("Name") for a in root.iter("DataArray")]
assert "RemnantID" in names, names
PY
"$ANALYZE" remnants snap.h5 --format json | "$PYTHON" -c "
import json, sys; r = json.load(sys.stdin)['remnants'][0]
for k in ('axis_b_over_a', 'axis_c_over_a', 'volume_alpha', 'volume_hull', 'radius_equiv', 'bulk_density', 'surface_area_alpha'):
    assert isinstance(r[k], float), (k, r)
for k in ('axis_a', 'axis_b', 'axis_c'):
    assert len(r[k]) == 3 and abs(sum(c * c for c in r[k]) - 1) < 1e-9, (k, r[k])
" || fail "remnants json shape keys"
# --surface beside the table on standard output is refused (exit 2); a bad alpha too.
set +e
"$ANALYZE" remnants snap.h5 --surface - > /dev/null 2> e.txt; rc=$?
[ $rc -eq 2 ] || fail "--surface - exit $rc"
"$ANALYZE" remnants snap.h5 --alpha-spacings 0 > /dev/null 2> e.txt; rc=$?
[ $rc -eq 2 ] && grep -q "alpha-spacings" e.txt || fail "--alpha-spacings 0 exit $rc"
set -e
# The clumps table is unchanged.
"$ANALYZE" clumps snap.h5 > c.tsv
head -1 c.tsv | grep -q $'^id\tn_particles\tmass\tmass_fraction\tx\ty\tz\tvx\tvy\tvz\tmass_400\tmass_401$' || fail "clumps header: $(head -1 c.tsv)"
echo "analyze remnants shape: ok"
