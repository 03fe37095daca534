#!/usr/bin/env bash
# `icgen body --relax` over MPI ranks (issue 22): the settling run is a scene (hydro with the
# interface density, tree gravity, damping), run in memory over the ranks; rank 0 writes the
# settled body, byte for byte the one-process body, on 2 and 3 ranks, spinning (damping
# towards the rotating frame) too. Only `icgen body --relax` runs over ranks: the other icgen
# commands are refused in one line.
set -euo pipefail
: "${ICGEN:?}" "${MPIEXEC:?}"
source "$(dirname "${BASH_SOURCE[0]}")/../support/mpi_script.sh"

body=(body --mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite --particles 2000
  --relax --relax-time 2 --quiet)
"$ICGEN" "${body[@]}" -o serial.h5 2> serial.txt || fail "one process: $(cat serial.txt)"
grep -q "relax criterion" serial.txt || fail "no relax report: $(cat serial.txt)"
for n in 2 3; do
  launch $n "$ICGEN" "${body[@]}" -o ranks_$n.h5 2> ranks_$n.txt || fail "$n ranks: $(cat ranks_$n.txt)"
  cmp -s serial.h5 ranks_$n.h5 || fail "the body relaxed on $n ranks differs from one process's"
  # Rank 0 reports once: the same lines as one process (but the wall times).
  [ "$(sed -E 's/[0-9.]+ s([ ,]|$)/T s\1/g' ranks_$n.txt)" = \
    "$(sed -E 's/[0-9.]+ s([ ,]|$)/T s\1/g' serial.txt)" ] ||
    fail "$n ranks reported: $(cat ranks_$n.txt)"
done
"$ICGEN" "${body[@]}" --spin-period 5 -o spin_serial.h5 2>/dev/null
launch 2 "$ICGEN" "${body[@]}" --spin-period 5 -o spin_2.h5 2>/dev/null
cmp -s spin_serial.h5 spin_2.h5 || fail "the spinning body relaxed on 2 ranks differs"

status=0
launch 2 "$ICGEN" body --mass 0.107 --mass-unit earth --layer granite --particles 500 \
  -o plain.h5 2> err.txt || status=$?
[ "$status" -ne 0 ] && [ "$(grep -c 'only sphrun and icgen body --relax run over' err.txt)" -eq 1 ] ||
  fail "icgen body without --relax on 2 ranks: exit $status, $(cat err.txt)"
[ ! -e plain.h5 ] || fail "a refused icgen wrote its output"
echo "icgen relax over ranks: the settled bodies equal one process's on 2 and 3 ranks"
