# The sanitizers' run-time options for scripts/sanitize.sh and scripts/fuzz.sh (sourced).
# detect_leaks=0: HDF5 and VTK keep allocations past exit by design; leaks are not the aim.
# allocator_may_return_null=1: HDF5 asks malloc for terabytes on some damaged files and
#   handles the refusal; ASan would otherwise abort there.
# suppressions: scripts/asan.supp (HDF5's own reads of freed memory on damaged files).
here_sanitizer=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:allocator_may_return_null=1:suppressions=$here_sanitizer/asan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
