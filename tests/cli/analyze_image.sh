#!/usr/bin/env bash
# analyze image and analyze movie from the command line (issue 24): figures drawn without a
# display (DISPLAY unset), their size, the look against golden pixel statistics, the options'
# errors, PNG frames and an MP4 on one colour range, and nothing left behind on an error.
#   UPDATE_GOLDEN=1 ANALYZE=... PYTHON=... SRC_DIR=... bash tests/cli/analyze_image.sh
# rewrites tests/golden/image_statistics.txt after a deliberate change of the look.
set -euo pipefail
: "${ANALYZE:?}" "${PYTHON:?}" "${SRC_DIR:?}"
unset DISPLAY
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# Two uniform lattice spheres (deterministic: no random numbers) at t = 3600 s.
"$PYTHON" - <<'PY'
import numpy as np, h5py, os
def sphere(R, n, c, rho):
    d = 2 * R / n; g = (np.arange(n) + 0.5) * d - R
    x = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    x = x[(x**2).sum(1) < R * R] + c
    return x, np.full(len(x), rho * d**3), np.full(len(x), 1.2348 * d), np.full(len(x), rho)
a = sphere(6.4e6, 24, [0, 0, 0], 5000.0); b = sphere(3.2e6, 12, [1.2e7, 0, 0], 3000.0)
x, m, h, rho = [np.concatenate([a[k], b[k]]) for k in range(4)]
os.makedirs("run", exist_ok=True)
for k, t in enumerate([0.0, 3600.0]):
    with h5py.File(f"run/snapshot_{k:04d}.h5", "w") as f:
        f.create_group("Header").attrs["Time"] = [t]
        p = f.create_group("Parameters"); p.attrs["hydro:kernel"] = "cubic_spline"
        g = f.create_group("PartType0")
        n = len(m)
        for name, val in dict(Coordinates=x + [t * 1000.0, 0, 0], Velocities=np.tile([1000.0, 0, 0], (n, 1)),
                              Masses=m, SmoothingLengths=h, InternalEnergies=np.full(n, 1e6),
                              ParticleIDs=np.arange(1, n + 1), MaterialIDs=np.full(n, 400, np.int32),
                              Densities=rho, Pressures=np.linspace(1e8, 1e10, n)).items():
            g[name] = val
PY

"$ANALYZE" image run/snapshot_0001.h5 --pixels 200 -o proj.png
"$ANALYZE" image run/snapshot_0001.h5 --pixels 160x120 --slice z=0 --colour-map magma -o slice.png
"$ANALYZE" image run/snapshot_0001.h5 --pixels 120 --field Pressures --normal 1,1,1 --log \
  --range 1e8:1e10 -o pressure.png
"$ANALYZE" image run/snapshot_0001.h5 --pixels 120 --field Pressures --slice centre --normalise \
  -o pslice.png

# Size and look: the statistics of each picture (size, mean colour, share of white paper and of
# the colour map's darkest colour) against the golden values; colours within 1.5 of 255 and
# shares within 0.01 allow for compilers' last-bit differences, not for a changed look.
"$PYTHON" - "$SRC_DIR/tests/golden/image_statistics.txt" "${UPDATE_GOLDEN:-0}" <<'PY'
import sys, matplotlib.image as mi, numpy as np
golden, update = sys.argv[1], sys.argv[2] == "1"
rows = []
for name in ["proj.png", "slice.png", "pressure.png", "pslice.png"]:
    a = (mi.imread(name)[..., :3] * 255).round()
    white = (a == 255).all(axis=2).mean()
    dark = (a.sum(axis=2) < 150).mean()
    rows.append([name, a.shape[1], a.shape[0], *a.reshape(-1, 3).mean(0), white, dark])
if update:
    with open(golden, "w") as f:
        f.write("# name width height mean_r mean_g mean_b white_share dark_share (tests/cli/analyze_image.sh)\n")
        for r in rows: f.write("%s %d %d %.3f %.3f %.3f %.4f %.4f\n" % tuple(r))
    sys.exit(0)
ref = {l.split()[0]: l.split()[1:] for l in open(golden) if not l.startswith("#")}
for r in rows:
    g = [float(v) for v in ref[r[0]]]
    assert r[1] == g[0] and r[2] == g[1], f"{r[0]}: size {r[1]}x{r[2]} != {g[0]}x{g[1]}"
    for k in (3, 4, 5):
        assert abs(r[k] - g[k - 1]) < 1.5, f"{r[0]}: mean colour {r[3:6]} != {g[2:5]}"
    for k in (6, 7):
        assert abs(r[k] - g[k - 1]) < 0.01, f"{r[0]}: shares {r[6:8]} != {g[5:7]}"
PY

# Standard output carries the same PNG.
"$ANALYZE" image run/snapshot_0001.h5 --pixels 200 -o - > piped.png
cmp -s proj.png piped.png || fail "image -o - differs from the file"

# Errors name the option and leave nothing behind.
expect_error() {  # expect_error TEXT COMMAND...
  local text=$1; shift
  set +e; "$@" > /dev/null 2> err.txt; local rc=$?; set -e
  [ "$rc" -ne 0 ] || fail "$* succeeded"
  grep -q -- "$text" err.txt || fail "$*: message lacks '$text': $(cat err.txt)"
}
expect_error "--slice" "$ANALYZE" image run/snapshot_0001.h5 --slice q=3 -o e.png
expect_error "--pixels" "$ANALYZE" image run/snapshot_0001.h5 --pixels 10x5 -o e.png
expect_error "--range" "$ANALYZE" image run/snapshot_0001.h5 --range 5:1 -o e.png
expect_error "--range" "$ANALYZE" image run/snapshot_0001.h5 --log --range 0:1 -o e.png
expect_error "viridis" "$ANALYZE" image run/snapshot_0001.h5 --colour-map jet -o e.png
expect_error "--normal" "$ANALYZE" image run/snapshot_0001.h5 --normal 0,0,0 -o e.png
expect_error "Temperatures" "$ANALYZE" image run/snapshot_0001.h5 --field Temperatures -o e.png
[ ! -e e.png ] || fail "output left behind after an error"

# A movie as frames and as MP4, one colour range: both frames' colour bars are identical.
"$ANALYZE" movie run --pixels 100 -o frames 2> /dev/null
[ -f frames/frame_0000.png ] && [ -f frames/frame_0001.png ] || fail "frames missing"
"$PYTHON" - <<'PY'
import matplotlib.image as mi, numpy as np
a, b = mi.imread("frames/frame_0000.png"), mi.imread("frames/frame_0001.png")
assert a.shape == b.shape
# The colour bar and its tick labels (the rows below the map) are the same in every frame.
assert (a[-60:] == b[-60:]).all(), "colour bars differ between frames"
assert not (a[:-60] == b[:-60]).all(), "maps identical although the bodies moved"
PY
expect_error "already holds frames" "$ANALYZE" movie run --pixels 100 -o frames
"$ANALYZE" movie run --pixels 100 --fps 2 -o run.mp4 2> /dev/null
"$PYTHON" -c "import sys; b = open('run.mp4','rb').read(); sys.exit(not (len(b) > 1000 and b[4:8] == b'ftyp'))" ||
  fail "run.mp4 is not an MP4"
expect_error "does not exist" "$ANALYZE" movie run -o nowhere/run.mp4
echo "analyze_image: ok"
