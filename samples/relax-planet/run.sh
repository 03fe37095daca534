#!/usr/bin/env bash
# Build and relax one layered body, and print its quality figures: `icgen body --relax`
# settles the SEA-placed particles with libsph (hydro with the interface density estimate,
# AV, self-gravity, velocity damping with u held) and reports on standard error whether the
# relax criterion is met (every shell more than H from the surface and the layer boundaries
# within 1% of the profile, RMS speed below 1% of v_esc or, for a body held up by pressure, of
# the mean sound speed), the near-surface and near-boundary shells apart, every shell's error
# (with the interface estimate and, for comparison, the standard kernel sum on the same
# particles), wall time and particle-steps; the sample repeats the verdict last. analyze
# profile then gives the relaxed body's radial profile. Evolve the body
# with [hydro] density_estimate = "interface" (as samples/giant-impact/scene.toml does): it is
# in equilibrium for that estimate.
# Knobs (environment):
#   PARTICLES (5000)  MASS (0.107, Earth masses: Mars)  LAYERS ("iron:0.3 granite")
#   RELAX_TIME (8, dynamical times)  OUT (./relax_planet_out)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-5000}
MASS=${MASS:-0.107}
LAYERS=${LAYERS:-"iron:0.3 granite"}
RELAX_TIME=${RELAX_TIME:-8}
OUT=${OUT:-$PWD/relax_planet_out}
mkdir -p "$OUT"
layers=()
for l in $LAYERS; do layers+=(--layer "$l"); done
start=$SECONDS
"$ICGEN" body --mass "$MASS" --mass-unit earth "${layers[@]}" --particles "$PARTICLES" \
  --relax --relax-time "$RELAX_TIME" --quiet -o "$OUT/body.h5" 2>&1 | tee "$OUT/relax_report.txt" >&2
"$ANALYZE" profile "$OUT/body.h5" --bins 40 > "$OUT/profile.tsv"
grep -h "relax criterion: \(met\|NOT met\)$" "$OUT/relax_report.txt" | sed 's/^icgen: relax:/relax-planet:/' >&2
echo "relax-planet: body in $OUT/body.h5, report in $OUT/relax_report.txt," \
  "radial profile in $OUT/profile.tsv; $((SECONDS - start)) s" >&2
