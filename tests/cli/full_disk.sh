#!/usr/bin/env bash
# A full disk (issue 25, items 2 and 4): icgen, sphrun and analyze vtk stop with exit 1 and a
# message naming the file and the missing space (no segfault in HDF5's shutdown, no "wrote"),
# and an earlier good export is not replaced by a truncated one. Needs root (a 1 MB tmpfs);
# skipped (exit 77) without it, saying so.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${ANALYZE:?}" "${SRC_DIR:?}"
work=$(mktemp -d)
mkdir "$work/full"
if [ "$(id -u)" -ne 0 ] || ! mount -t tmpfs -o size=1M tmpfs "$work/full" 2> /dev/null; then
  echo "full_disk: skipped (needs root and tmpfs mounts to make a full disk)"
  rm -rf "$work"
  exit 77
fi
trap 'umount "$work/full" 2> /dev/null; rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_full() {  # expect_full TEXT COMMAND...: exit 1 (not a crash), TEXT in the message
  local text=$1; shift
  set +e; "$@" > out.txt 2> err.txt; local rc=$?; set -e
  [ "$rc" -eq 1 ] || fail "$* exited $rc, expected 1: $(cat err.txt)"
  grep -q -- "$text" err.txt || fail "$*: message lacks '$text': $(cat err.txt)"
}

expect_full "full/b.h5: no space left on the device: the file needs about" \
  "$ICGEN" body --mass 0.1 --layer iron:0.3 --layer granite --particles 20000 -o full/b.h5
[ -z "$(ls full)" ] || fail "icgen left $(ls full) behind"

"$ICGEN" body --mass 0.1 --layer iron:0.3 --layer granite --particles 8000 -o body.h5 2> /dev/null
# The run's outputs as a whole (3, estimated 4, snapshots of ~1 MB) are refused before it starts (a single
# snapshot that does not fit when it is due, the disk filled meanwhile, is refused as icgen's).
expect_full "full/run: no space left on the device: the run's about 4 snapshots of .* MB" \
  "$SPHRUN" "$SRC_DIR/samples/giant-impact/scene.toml" --ic body.h5 --out full/run \
  --set run.t_end=100 --set run.snapshot_every=50 --quiet
[ ! -e full/run/snapshot_0000.h5 ] || fail "sphrun left a partial snapshot"

# analyze vtk: a small export fits; with the disk then nearly full, a larger one into the same
# names fails loudly and the small one's files stay as they were.
rm -rf full/run
"$ICGEN" body --mass 0.1 --layer iron:0.3 --layer granite --particles 300 -o small.h5 2> /dev/null
"$ANALYZE" vtk small.h5 -o full/s.pvd 2> /dev/null
before=$(md5sum full/s_0000.vtu full/s.pvd)
dd if=/dev/zero of=full/fill bs=1k count=900 2> /dev/null || true
expect_full "full/s_0000.vtu: VTK could not write the file" "$ANALYZE" vtk body.h5 -o full/s.pvd
grep -q "wrote" out.txt err.txt && fail "analyze vtk reported success on a full disk"
[ "$(md5sum full/s_0000.vtu full/s.pvd)" = "$before" ] || fail "the earlier export was changed"
echo "full_disk: ok"
