#!/usr/bin/env bash
# sphrun's output folder is one run's (issue 25, item 3): a new run refuses a folder that holds
# another run's files unless --overwrite, which removes them first (so no old later snapshot
# survives to be shown as part of the new run) and leaves other files alone; a folder another
# run is writing (its lock held) is refused, also for --resume; a lock file left by a killed
# run does not block the next one.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${PYTHON:?}" "${SRC_DIR:?}"
# shellcheck source=../support/sod1d_run.sh
source "$SRC_DIR/tests/support/sod1d_run.sh"

"$SPHRUN" scene.toml --ic ic.h5 --out run --quiet
[ -f run/snapshot_0004.h5 ] || fail "first run lacks snapshot_0004.h5"
[ ! -e run/.sphrun.lock ] || fail "the lock file outlived the run"
echo "my notes" > run/notes.txt

# The same folder again: refused, nothing touched.
before=$(ls run | sort | md5sum)
expect_error "run: holds another run's files (checkpoint.h5, diagnostics.tsv, snapshot_0000.h5, ... (7 files)): choose another folder, resume it with --resume, or give --overwrite" \
  "$SPHRUN" scene.toml --ic ic.h5 --out run --quiet
[ "$(ls run | sort | md5sum)" = "$before" ] || fail "a refused run changed the folder"

# --overwrite: a shorter run leaves none of the old later snapshots, keeps the notes.
"$SPHRUN" scene.toml --ic ic.h5 --out run --overwrite --set run.t_end=0.005 --quiet
[ -f run/snapshot_0001.h5 ] || fail "overwriting run wrote no snapshot_0001.h5"
[ ! -e run/snapshot_0002.h5 ] && [ ! -e run/snapshot_0004.h5 ] || fail "old snapshots survived --overwrite"
[ "$(cat run/notes.txt)" = "my notes" ] || fail "--overwrite removed a file that is not the run's"

# A folder whose lock another process holds (a Python flock stands in for a running sphrun):
# refused for a new run and for --resume.
"$SPHRUN" scene.toml --ic ic.h5 --out run2 --quiet
"$PYTHON" -c "
import fcntl, sys, time
f = open('run2/.sphrun.lock', 'a'); fcntl.flock(f, fcntl.LOCK_EX)
open('held', 'w').close(); time.sleep(30)" &
holder=$!
for _ in $(seq 100); do [ -e held ] && break; sleep 0.1; done
[ -e held ] || fail "the stand-in holder did not take the lock"
expect_error "run2: another run is writing this folder" "$SPHRUN" scene.toml --ic ic.h5 --out run2 --overwrite --quiet
expect_error "run2: another run is writing this folder" "$SPHRUN" scene.toml --resume run2 --set run.t_end=0.03 --quiet
kill "$holder" 2> /dev/null || true
wait "$holder" 2> /dev/null || true
[ -f run2/snapshot_0004.h5 ] || fail "a refused --overwrite removed the locked run's files"

# A lock file left behind (a killed run) is not a lock.
echo 12345 > run2/.sphrun.lock
"$SPHRUN" scene.toml --resume run2 --set run.t_end=0.03 --quiet || fail "a stale lock file blocked --resume"
[ -f run2/snapshot_0005.h5 ] || fail "the resumed run did not go on"
# Runaway output (issue 25, item 8): a snapshot_every that would write 2 million files is
# refused before the run starts, with the estimate, unless --force; nothing is written.
expect_error "run3: this run would write about 2000002 snapshots of" \
  "$SPHRUN" scene.toml --ic ic.h5 --out run3 --set run.snapshot_every=1e-8 --quiet
[ -z "$(ls run3)" ] || fail "a refused run wrote $(ls run3)"
"$SPHRUN" scene.toml --ic ic.h5 --out run4 --set run.snapshot_every=1e-8 --set run.t_end=2e-7 \
  --quiet || fail "a short run with dense snapshots (22) was refused"
echo "run_folder: ok"
