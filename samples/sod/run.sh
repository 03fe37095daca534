#!/usr/bin/env bash
# Sod shock tube in 1D: initial conditions with icgen, the run with sphrun, and density
# against the exact Riemann solution as sod.png (plot.py, numpy + matplotlib + h5py).
#   PARTICLES (450)  total particles (8/9 in the dense half)
#   GAMMA (1.4)      adiabatic index
#   OUT (./sod_out)  output folder
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-450}
GAMMA=${GAMMA:-1.4}
OUT=${OUT:-$PWD/sod_out}
mkdir -p "$OUT"
"$ICGEN" sod --dimension 1 --particles "$PARTICLES" --gamma "$GAMMA" -o "$OUT/ic.h5"
"$SPHRUN" "$here/scene.toml" --ic "$OUT/ic.h5" --out "$OUT" --overwrite --set "materials.0.gamma=$GAMMA" --quiet
/usr/bin/python3 "$here/plot.py" "$OUT" "$GAMMA" "$OUT/sod.png"
echo "sod: plot in $OUT/sod.png"
