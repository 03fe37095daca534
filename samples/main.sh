#!/usr/bin/env bash
# The main sample (README's first command): the smallest whole pipeline over the three
# programs, chained through a pipe. icgen builds a 3D Sod shock tube, sphrun runs it with
# hydro and artificial viscosity, analyze reports conservation and exports a ParaView
# time series. Knob: PARTICLES (default 20000); OUT (default out/main).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/find_programs.sh"
PARTICLES=${PARTICLES:-20000}
OUT=${OUT:-out/main}
mkdir -p "$OUT"
"$ICGEN" sod --dimension 3 --particles "$PARTICLES" --gamma 1.6666666666666667 -o - |
  "$SPHRUN" "$here/main/scene.toml" --ic - --out "$OUT"
"$ANALYZE" conservation "$OUT"
"$ANALYZE" vtk "$OUT" -o "$OUT/run.pvd"
echo "main sample: open $OUT/run.pvd in ParaView (see README: Viewing a run)" >&2
