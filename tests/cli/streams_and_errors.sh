#!/usr/bin/env bash
# Issue 2 at the command line: standard streams (-o - and an input of -) give the same
# bytes as files; bad input exits non-zero with one line `PROGRAM: error: FILE: ...` and
# leaves no output; Ctrl-C never half-overwrites an existing result; --help/--version.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# --help and --version on every program.
for p in "$ICGEN" "$SPHRUN" "$ANALYZE"; do
  "$p" --help | grep -q "Usage" || fail "$p --help"
  "$p" --version | grep -q "sph toolchain" || fail "$p --version"
done

# Streams: a body through stdout equals the same body written to a file, read back.
"$ICGEN" sod --dimension 1 --particles 200 -o file.h5 2>/dev/null
"$ICGEN" sod --dimension 1 --particles 200 -o - 2>/dev/null > stream.h5
cmp -s file.h5 stream.h5 || "$PYTHON" - <<'PY' || fail "stream output differs from file output"
import h5py, numpy as np
a, b = h5py.File("file.h5"), h5py.File("stream.h5")
for k in a["PartType0"]:
    assert np.array_equal(a["PartType0"][k][:], b["PartType0"][k][:]), k
PY

cat > scene.toml <<'TOML'
[run]
t_end = 0.01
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
# Input from standard input gives the same run as from a file.
"$SPHRUN" scene.toml --ic file.h5 --out run_file --quiet
"$ICGEN" sod --dimension 1 --particles 200 -o - 2>/dev/null | "$SPHRUN" scene.toml --ic - --out run_pipe --quiet
"$PYTHON" - <<'PY' || fail "piped run differs from file run"
import h5py, numpy as np
a, b = h5py.File("run_file/snapshot_0001.h5"), h5py.File("run_pipe/snapshot_0001.h5")
for k in a["PartType0"]:
    assert np.array_equal(a["PartType0"][k][:], b["PartType0"][k][:]), k
PY

# A scene from standard input gives the same run as from its file (issue 25, item 10); its
# relative paths are the current folder's.
"$SPHRUN" - --ic file.h5 --out run_scene_pipe --quiet < scene.toml
"$PYTHON" - <<'PY' || fail "run of a piped scene differs from the file's run"
import h5py, numpy as np
a, b = h5py.File("run_file/snapshot_0001.h5"), h5py.File("run_scene_pipe/snapshot_0001.h5")
for k in a["PartType0"]:
    assert np.array_equal(a["PartType0"][k][:], b["PartType0"][k][:]), k
PY

# Bad input: exit code, one-line message naming the file, and no output left behind.
expect_error() {  # expected-code message-fragment command...
  local code=$1 fragment=$2; shift 2
  set +e
  "$@" > out.txt 2> err.txt
  local rc=$?
  set -e
  [ "$rc" -eq "$code" ] || fail "exit $rc (expected $code): $* -- $(cat err.txt)"
  grep -qF -- "$fragment" err.txt || fail "message lacks '$fragment': $(cat err.txt)"
  [ "$(grep -c 'error' err.txt)" -eq 1 ] || fail "more than one error line: $(cat err.txt)"
}
expect_error 1 "missing.h5: no such file" "$SPHRUN" scene.toml --ic missing.h5 --out bad1
expect_error 1 "the scene and the initial conditions cannot both be read from standard input" \
  "$SPHRUN" - --ic - --out bad_streams < scene.toml
printf '[hydro]\netaa = 1\n' | expect_error 1 "-: [hydro] unknown key 'etaa'" "$SPHRUN" - --ic file.h5 --out bad_scene
echo "not hdf5" > text.h5
expect_error 1 "text.h5: is not an HDF5 file" "$SPHRUN" scene.toml --ic text.h5 --out bad2
"$PYTHON" - <<'PY'
import h5py, numpy as np, shutil
for name, edit in [("nan.h5", lambda f: f["PartType0/InternalEnergies"].__setitem__(3, np.nan)),
                   ("dup.h5", lambda f: f["PartType0/ParticleIDs"].__setitem__(5, 1)),
                   ("mat.h5", lambda f: f["PartType0/MaterialIDs"].__setitem__(2, 777)),
                   ("mass.h5", lambda f: f["PartType0/Masses"].__setitem__(0, -1.0)),
                   ("noh.h5", lambda f: [f["PartType0"].__delitem__(k) for k in ("SmoothingLengths", "SmoothingLength")]),
                   ("late.h5", lambda f: f["Header"].attrs.__setitem__("Time", [0.02])),
                   ("nantime.h5", lambda f: f["Header"].attrs.__setitem__("Time", [np.nan])),
                   ("early.h5", lambda f: f["Header"].attrs.__setitem__("Time", [-0.01])),
                   ("nomat.h5", lambda f: f["PartType0"].__delitem__("MaterialIDs")),
                   ("fast.h5", lambda f: f["PartType0/Velocities"].__setitem__(7, [3e8, 0, 0]))]:
    shutil.copy("file.h5", name)
    with h5py.File(name, "r+") as f:
        edit(f)
PY
expect_error 1 "nan.h5: /PartType0/InternalEnergies entry 3 is not finite" "$SPHRUN" scene.toml --ic nan.h5 --out bad3
expect_error 1 "dup.h5: /PartType0/ParticleIDs: duplicate ID 1" "$SPHRUN" scene.toml --ic dup.h5 --out bad4
expect_error 1 "mat.h5: /PartType0/MaterialIDs entry 2: unknown material ID 777" "$SPHRUN" scene.toml --ic mat.h5 --out bad5
expect_error 1 "mass.h5: /PartType0/Masses entry 0 is not positive" "$SPHRUN" scene.toml --ic mass.h5 --out bad6
expect_error 1 "required dataset /PartType0/SmoothingLengths" "$SPHRUN" scene.toml --ic noh.h5 --out bad7
# A speed not below light's is a broken file, not a run whose forces turn NaN (issue 25,
# item 12; unit/loud_trouble_blame.cpp for such a speed reached during a run).
expect_error 1 "fast.h5: /PartType0/Velocities entry 7: speed 3e+08 m/s is not below the speed of light" \
  "$SPHRUN" scene.toml --ic fast.h5 --out bad_fast
# Nothing to run is an error, not "0 steps" and success (issue 25, item 9).
expect_error 1 "late.h5: /Header Time 0.02 s is not before [run] t_end = 0.01 s" "$SPHRUN" scene.toml --ic late.h5 --out bad8
expect_error 1 "nantime.h5: /Header Time is not finite" "$SPHRUN" scene.toml --ic nantime.h5 --out bad9
# A run may start at a negative time: it writes its first snapshot there and runs to t_end
# (it used to report a collapsed time step at step 0; issue 25, item 12).
"$SPHRUN" scene.toml --ic early.h5 --out early --quiet 2>early.err || fail "negative start time: $(cat early.err)"
[ -e early/snapshot_0000.h5 ] || fail "negative start time: no first snapshot"
# A CFL number above 1 is warned about (issue 25, item 9).
"$SPHRUN" scene.toml --ic file.h5 --out cfl10 --set hydro.cfl=10 --set run.max_steps=2 2> cfl.err >/dev/null || true
grep -q "warning: \[hydro\] cfl = 10 is above 1" cfl.err || fail "no warning for cfl = 10: $(cat cfl.err)"
# A 1D IC does not run as 3D: the file's Dimension is the scene's (issue 25, item 9).
expect_error 1 "file.h5: /Header Dimension is 1 but the scene's [run] dimension is 3" \
  "$SPHRUN" scene.toml --ic file.h5 --out bad11 --set run.dimension=3
# A step below the default floor says what the floor is (t_end = 1e300: 1e-12 of it).
expect_error 1 "(1e-12 of t_end: more than 1e12 steps to go; run.dt_min sets the floor)" \
  "$SPHRUN" scene.toml --ic file.h5 --out huge --set run.t_end=1e300
# An IC without MaterialIDs runs only if the scene defines the ideal gas it becomes
# (issue 25, item 7): scene.toml has [materials.0], scene_nomat.toml not.
grep -v -e '^\[materials.0\]' -e '^gamma = 1.4' scene.toml > scene_nomat.toml
expect_error 1 "nomat.h5: /PartType0/MaterialIDs is missing" "$SPHRUN" scene_nomat.toml --ic nomat.h5 --out bad10
"$SPHRUN" scene.toml --ic nomat.h5 --out good_gas --quiet 2>/dev/null \
  || fail "an IC without MaterialIDs refused although the scene has [materials.0]"
for d in bad1 bad2 bad3 bad4 bad5 bad6 bad7 bad8 bad9 bad10 bad11; do
  [ ! -e "$d/snapshot_0000.h5" ] || fail "$d: a snapshot was written for bad input"
done
expect_error 1 "output folder '/nonexistent-dir' does not exist" "$ICGEN" sod --dimension 1 --particles 100 -o /nonexistent-dir/x.h5
expect_error 2 "unknown section [hydr]" "$SPHRUN" scene.toml --set hydr.eta=1 --ic file.h5
expect_error 2 "[hydro] has no key 'etaa'" "$SPHRUN" scene.toml --set hydro.etaa=1 --ic file.h5
sed 's/^\[hydro\]$/[hydro]\netaa = 1/' scene.toml > scene2.toml
expect_error 1 "[hydro] unknown key" "$SPHRUN" scene2.toml --ic file.h5
expect_error 2 "" "$SPHRUN" --no-such-flag
expect_error 2 "" "$ICGEN" sod --particles notanumber
# Thread counts: 0 or far above the cores is refused with the range, not a crash in the OpenMP
# runtime or a 300-digit bound (issue 25, items 5 and 12).
expect_error 2 "--particles: must be a positive number, got -5" "$ICGEN" sod --particles -5 -o neg.h5
expect_error 2 "unknown subcommand 'bogus' (subcommands: body," "$ICGEN" bogus
expect_error 2 "--threads: must be a whole number from 1 to" "$SPHRUN" scene.toml --threads 0
expect_error 2 "--threads: must be a whole number from 1 to" "$SPHRUN" scene.toml --threads 100000
expect_error 2 "OMP_NUM_THREADS must be a whole number from 1 to" env OMP_NUM_THREADS=100000 "$ICGEN" sod --particles 10 -o t.h5

# Ctrl-C during a long write leaves the existing result whole and no temporary behind.
"$ICGEN" sod --dimension 1 --particles 100 -o keep.h5 2>/dev/null
before=$(md5sum keep.h5)
"$ICGEN" sod --dimension 3 --particles 3000000 -o keep.h5 2>/dev/null &
pid=$!
# The interrupt while the temporary file is being written (it appears when the write
# starts; the whole run takes under a second here, so a fixed sleep missed it).
for _ in $(seq 1 500); do
  ls -a | grep -q '\.tmp\.' && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.01
done
kill -INT "$pid" 2>/dev/null || true
set +e; wait "$pid"; rc=$?; set -e
# The interrupt may land after the rename, as the program exits (a race the test cannot
# close): then keep.h5 is the new file, and it must be whole. Never a half-written file.
if [ "$rc" -ne 0 ] && [ "$(md5sum keep.h5)" != "$before" ]; then
  "$PYTHON" -c "import h5py; c = h5py.File('keep.h5')['PartType0/Coordinates']; assert c.shape[0] > 1000; c[-1]" \
    || fail "interrupted write left keep.h5 neither the old file nor a whole new one"
fi
ls -a | grep -q '\.tmp\.' && fail "a temporary file was left behind"
echo "streams_and_errors: all checks passed"
