# Sourced by the tests/mpi/*.sh scripts: OpenMPI allowed as root and oversubscribed, one
# thread per rank, `launch N PROGRAM ARGS` on N ranks, a scratch folder removed at exit (the
# current folder), and `fail MESSAGE`.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
launch() { local n=$1; shift; "$MPIEXEC" --oversubscribe --bind-to none -np "$n" "$@"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
