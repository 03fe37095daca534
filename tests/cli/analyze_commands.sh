#!/usr/bin/env bash
# analyze vtk/clumps/remnants/disk/profile/image/conservation from the command line, and the bad
# inputs the issue lists (empty file, run folder without snapshots, snapshot without
# velocities or potentials where needed): each exits 1 with one line naming the file.
set -euo pipefail
: "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$PYTHON" - <<'PY'
import numpy as np, h5py, os
rng = np.random.default_rng(1)
def ball(n, M, R, c, vx, mat):
    x = rng.uniform(-1, 1, (3 * n, 3)); x = x[(x**2).sum(1) <= 1][:n] * R + c
    return x, np.tile([vx, 0, 0], (n, 1)), np.full(n, M / n), np.full(n, 1.5 * R * (4.19 / n) ** (1/3)), np.full(n, mat)
G = 6.6743e-11; M1, M2, d = 6e24, 6e23, 3e7
vr = 1.5 * np.sqrt(2 * G * (M1 + M2) / d)
a = ball(3000, M1, 6.4e6, 0, -vr * M2 / (M1 + M2), 400); b = ball(1000, M2, 3e6, [d, 0, 0], vr * M1 / (M1 + M2), 401)
x, v, m, h, mat = [np.concatenate([a[k], b[k]]) for k in range(5)]
os.makedirs("run", exist_ok=True)
def write(path, t, skip=()):
    with h5py.File(path, "w") as f:
        f.create_group("Header").attrs["Time"] = [t]
        g = f.create_group("PartType0")
        data = dict(Coordinates=x, Velocities=v, Masses=m, SmoothingLengths=h,
                    InternalEnergies=np.full(len(m), 1e6), ParticleIDs=np.arange(1, len(m) + 1),
                    MaterialIDs=mat.astype(np.int32), Densities=np.full(len(m), 4000.0))
        for k, val in data.items():
            if k not in skip: g[k] = val
for k, t in enumerate([0.0, 50.0]): write(f"run/snapshot_{k:04d}.h5", t)
write("novel.h5", 0.0, skip=("Velocities",))
PY

# vtk: a run folder -> .pvd with both times and two .vtu files
"$ANALYZE" vtk run -o out.pvd
[ -f out_0000.vtu ] && [ -f out_0001.vtu ] || fail "vtu files missing"
grep -q 'timestep="50"' out.pvd || fail "pvd lacks time 50"
grep -q 'AppendedData' out_0000.vtu || fail "not appended binary"

# clumps and remnants: two bodies, largest first, contract columns
"$ANALYZE" clumps run/snapshot_0000.h5 > clumps.tsv
head -1 clumps.tsv | grep -q $'^id\tn_particles\tmass\tmass_fraction\tx\ty\tz\tvx\tvy\tvz\tmass_400\tmass_401$' || fail "clumps header"
[ "$(wc -l < clumps.tsv)" -eq 3 ] || fail "expected 2 clumps"
"$ANALYZE" clumps run/snapshot_0000.h5 --format json --write-ids ids.h5 | "$PYTHON" -c "
import json, sys; d = json.load(sys.stdin); assert len(d['clumps']) == 2 and d['clumps'][0]['n_particles'] == 3000, d"
"$PYTHON" -c "import h5py; import numpy as np; a = h5py.File('ids.h5')['PartType0/ClumpIDs'][:]; assert (a == 1).sum() == 3000 and set(np.unique(a)) <= {0, 1, 2}"
"$ANALYZE" remnants run/snapshot_0000.h5 --format json | "$PYTHON" -c "
import json, sys; d = json.load(sys.stdin); r = d['remnants']
assert len(r) == 2 and r[0]['n_particles'] == 3000 and r[1]['n_particles'] == 1000, r
assert 'spin_period' in r[0] and 'escaping_mass' in d"
"$ANALYZE" remnants - < run/snapshot_0000.h5 | head -1 | grep -q $'\tspin_period\t' || fail "remnants tsv from stdin"
# disk: the companion recedes at 1.5 v_esc: planet 3000, escaping 1000, no disk
"$ANALYZE" disk run/snapshot_0000.h5 --format json | "$PYTHON" -c "
import json, sys; d = json.load(sys.stdin); c = {x['component']: x for x in d['components']}
assert c['planet']['n_particles'] == 3000 and c['escaping']['n_particles'] == 1000, c
assert c['disk']['n_particles'] == 0 and d['predicted_satellite_mass'] == 0, d"
"$ANALYZE" disk run/snapshot_0000.h5 --write-ids disk_ids.h5 > /dev/null 2>&1
"$PYTHON" -c "import h5py; a = h5py.File('disk_ids.h5')['PartType0/DiskComponents'][:]; assert (a == 0).sum() == 3000 and (a == 2).sum() == 1000"
"$ANALYZE" disk run/snapshot_0000.h5 2> /dev/null | head -1 | grep -q $'^component\tn_particles\tmass\tmass_fraction\tx\ty\tz\tvx\tvy\tvz\tmass_400\tmass_401\tspin_period\tL_x\tL_y\tL_z$' || fail "disk header"
"$ANALYZE" profile run/snapshot_0000.h5 --bins 10 | head -1 | grep -q '^r,m_enc,rho,P,T,u,material_id' || fail "profile header"
"$ANALYZE" image run/snapshot_0000.h5 --field Densities -o pic.png
"$PYTHON" -c "import sys; sys.exit(open('pic.png','rb').read(8) != b'\x89PNG\r\n\x1a\n')" || fail "not a PNG"
# -o - puts the same PNG on standard output, and no file named "-" (issue 25, item 10).
"$ANALYZE" image run/snapshot_0000.h5 --field Densities -o - > piped.png
cmp -s pic.png piped.png || fail "image -o - differs from the file"
[ ! -e ./- ] || fail "image -o - wrote a file named -"

# Counts, iterations and frame rates below 1 are usage errors (exit 2) naming the option, not a
# wrapped 2^64 - 1 (issue 25, item 9).
for args in "remnants run/snapshot_0000.h5 --min-particles -1" \
            "remnants run/snapshot_0000.h5 --max-remnants 0" \
            "remnants run/snapshot_0000.h5 --max-iterations -5" \
            "disk run/snapshot_0000.h5 --max-iterations 0" \
            "clumps run/snapshot_0000.h5 --min-particles 0" \
            "movie run --fps 0 -o m.mp4"; do
  set +e
  # shellcheck disable=SC2086
  "$ANALYZE" $args > /dev/null 2> err.txt
  rc=$?
  set -e
  [ "$rc" -eq 2 ] || fail "analyze $args exited $rc, expected 2"
  grep -q "must be a whole number of at least 1, got" err.txt || fail "analyze $args: $(cat err.txt)"
done

# --write-ids beside a table on standard output: not "-" and not /dev/stdout, where the
# snapshot and the table would mix (issue 25, item 10); a file works.
for target in - /dev/stdout; do
  for cmd in clumps remnants disk; do
    set +e
    "$ANALYZE" $cmd run/snapshot_0000.h5 --write-ids "$target" > mixed.out 2> err.txt
    rc=$?
    set -e
    [ "$rc" -eq 2 ] || fail "analyze $cmd --write-ids $target exited $rc, expected 2"
    grep -q "standard output carries the table" err.txt || fail "analyze $cmd --write-ids $target: $(cat err.txt)"
    [ ! -s mixed.out ] || fail "analyze $cmd --write-ids $target wrote to standard output"
  done
done
"$ANALYZE" clumps run/snapshot_0000.h5 --write-ids ids.h5 > ids.tsv
[ -s ids.h5 ] && [ "$(wc -l < ids.tsv)" -eq 3 ] || fail "clumps --write-ids ids.h5"

# bad input: exit 1, one line naming the file
expect_error() {  # expect_error NEEDLE command...
  local needle=$1; shift
  set +e; "$@" > /dev/null 2> err.txt; local rc=$?; set -e
  [ "$rc" -eq 1 ] || fail "$* exited $rc, expected 1"
  [ "$(wc -l < err.txt)" -eq 1 ] || fail "$*: more than one line: $(cat err.txt)"
  grep -q -- "$needle" err.txt || fail "$*: message lacks '$needle': $(cat err.txt)"
}
: > empty.h5
expect_error "empty.h5" "$ANALYZE" clumps empty.h5
expect_error "empty.h5" "$ANALYZE" vtk empty.h5 -o e.pvd
mkdir -p emptyrun
expect_error "emptyrun" "$ANALYZE" vtk emptyrun -o e.pvd
# A bad snapshot part-way through an export (issue 25, item 10): the earlier export into the
# same names stays as it was, and no new file or staging folder is left.
mkdir -p again && "$ANALYZE" vtk run/snapshot_0000.h5 -o again/x.pvd 2> /dev/null
before=$(cd again && ls -A | sort && md5sum x.pvd x_0000.vtu)
echo "not hdf5" > broken.h5
expect_error "broken.h5: is not an HDF5 file" "$ANALYZE" vtk run broken.h5 -o again/x.pvd
[ "$(cd again && ls -A | sort && md5sum x.pvd x_0000.vtu)" = "$before" ] || fail "a failed export changed the earlier one"
expect_error "emptyrun" "$ANALYZE" conservation emptyrun
expect_error "Velocities" "$ANALYZE" remnants novel.h5
expect_error "novel.h5" "$ANALYZE" remnants novel.h5
expect_error "Velocities" "$ANALYZE" disk novel.h5
expect_error "Potentials" "$ANALYZE" profile run/snapshot_0000.h5 --center potential
expect_error "Temperatures" "$ANALYZE" image run/snapshot_0000.h5 --field Temperatures -o t.png
# 1e8 shells would write gigabytes of empty rows (issue 25, item 8).
expect_error "--bins: 100000000 shells for 4000 particles: at most 4000" "$ANALYZE" profile run/snapshot_0000.h5 --bins 100000000 -o t.csv
[ ! -e e.pvd ] && [ ! -e t.png ] && [ ! -e t.csv ] || fail "output left behind after an error"
echo "analyze_commands: ok"
