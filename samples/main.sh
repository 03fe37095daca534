#!/usr/bin/env bash
# The main sample (README's first command): the giant impact of samples/giant-impact/ —
# two relaxed, differentiated Mars-mass bodies collided at 45 degrees and 1.2 v_esc, then the
# remnants and disk tables, a ParaView time series and a quick-look PNG. Knobs as there
# (PARTICLES per body, default 5000; OUT, default out/giant-impact).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
export OUT=${OUT:-$PWD/out/giant-impact}
exec "$here/giant-impact/run.sh"
