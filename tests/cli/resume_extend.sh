#!/usr/bin/env bash
# --resume continues the run as it ran (issue 25, item 6): the recorded settings (scene entries
# and the first run's --set) unless this command overrides them, every snapshot due when a
# finished run is extended, the extension equal bit for bit to one uninterrupted run, and the
# options a resume cannot honour (--ic, --out, a run already at its t_end) refused.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${PYTHON:?}" "${SRC_DIR:?}"
# shellcheck source=../support/sod1d_run.sh
SOD1D_T_END=0.05
source "$SRC_DIR/tests/support/sod1d_run.sh"

# A run to 0.01 with its own CFL number; a resume without --set would have run on to the
# scene file's t_end (0.05) with its CFL (0.2): now it says the run is complete.
"$SPHRUN" scene.toml --ic ic.h5 --out part --set run.t_end=0.01 --set hydro.cfl=0.1 --quiet
expect_error "part: the run has reached its t_end = 0.01 s: nothing to resume" \
  "$SPHRUN" scene.toml --resume part --quiet
expect_error "--ic: cannot be given with --resume" "$SPHRUN" scene.toml --resume part --ic ic.h5 --set run.t_end=0.02 --quiet
expect_error "--out: cannot be given with --resume" "$SPHRUN" scene.toml --resume part --out other --set run.t_end=0.02 --quiet
[ ! -e other ] || fail "a refused resume created --out"

# Extended to 0.02: the snapshots at 0.015 and 0.02 are written, with the recorded CFL, and
# equal those of one run to 0.02 bit for bit (same for the diagnostics' physics columns).
"$SPHRUN" scene.toml --resume part --set run.t_end=0.02 --quiet
"$SPHRUN" scene.toml --ic ic.h5 --out whole --set run.t_end=0.02 --set hydro.cfl=0.1 --quiet
"$PYTHON" - <<'PY' || fail "the extended run differs from the uninterrupted one"
import h5py, numpy as np
for k in (3, 4):
    a, b = h5py.File(f"part/snapshot_{k:04d}.h5"), h5py.File(f"whole/snapshot_{k:04d}.h5")
    assert a["Header"].attrs["Time"] == b["Header"].attrs["Time"] == [0.015, 0.02][k - 3], k
    assert a["Parameters"].attrs["hydro:cfl"] == b"0.1", a["Parameters"].attrs["hydro:cfl"]
    for name in a["PartType0"]:
        assert np.array_equal(a["PartType0"][name][:], b["PartType0"][name][:]), (k, name)
PY
diff <(cut -f1-13 part/diagnostics.tsv) <(cut -f1-13 whole/diagnostics.tsv) > /dev/null ||
  fail "the extended run's diagnostics differ from the uninterrupted run's"
echo "resume_extend: ok"
