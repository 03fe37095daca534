# Sourced by the tests/mpi/*.sh scripts: OpenMPI allowed as root and oversubscribed, one
# thread per rank, `launch N PROGRAM ARGS` on N ranks, a scratch folder removed at exit (the
# current folder), `fail MESSAGE`, and the comparisons of a run with the serial one.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
launch() { local n=$1; shift; "$MPIEXEC" --oversubscribe --bind-to none -np "$n" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

same_datasets() {  # same_datasets SNAPSHOT SNAPSHOT LABEL: every particle dataset equal
  "${PYTHON:-/usr/bin/python3}" - "$1" "$2" "$3" <<'PY' || fail "$3: datasets differ"
import sys, h5py, numpy as np
a, b = h5py.File(sys.argv[1]), h5py.File(sys.argv[2])
bad = [k for k in a["PartType0"] if not np.array_equal(a["PartType0"][k][()], b["PartType0"][k][()])]
assert not bad, "%s: datasets differ: %s" % (sys.argv[3], bad)
PY
}

same_run() {  # same_run REFERENCE_DIR RUN_DIR LABEL
  local f
  for f in "$1"/snapshot_*.h5; do
    cmp -s "$f" "$2/$(basename "$f")" || fail "$3: $(basename "$f") differs from the serial run's"
  done
  # Physics columns (step .. L_z) and p_scale, active; not wall time, updates/s, phase times.
  cmp -s <(cut -f1-13,25- "$1/diagnostics.tsv") <(cut -f1-13,25- "$2/diagnostics.tsv") ||
    fail "$3: diagnostics differ from the serial run's"
}
