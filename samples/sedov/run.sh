#!/usr/bin/env bash
# Sedov-Taylor blast in 3D: initial conditions with icgen, the run with sphrun, and the radial
# density against the similarity solution as sedov.png (plot.py, numpy + matplotlib + h5py).
#   PARTICLES (4096)   particles (rounded to n^3, n even: 16^3 as in Phantom's test)
#   OUT (./sedov_out)  output folder
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-4096}
OUT=${OUT:-$PWD/sedov_out}
mkdir -p "$OUT"
"$ICGEN" sedov --particles "$PARTICLES" -o "$OUT/ic.h5"
"$SPHRUN" "$here/scene.toml" --ic "$OUT/ic.h5" --out "$OUT" --overwrite --quiet
/usr/bin/python3 "$here/plot.py" "$OUT" "$OUT/sedov.png"
echo "sedov: plot in $OUT/sedov.png"
