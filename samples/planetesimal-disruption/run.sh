#!/usr/bin/env bash
# Planetesimal disruption: a 100 km diameter basalt target (radius 50 km, relaxed by icgen)
# hit by a smaller basalt projectile (radius PROJECTILE_KM, default 12 km) at 3 km/s and 45
# degrees. Prints the largest bound remnant's mass fraction M_lr / M_tot and the specific
# impact energy Q = (1/2) m_p v^2 / M_t (J/kg), against Benz & Asphaug (1999)'s basalt Q_D*
# at 3 km/s for this target radius (1.05e5 J/kg: benz_asphaug.sh beside this script).
# Hydrodynamics by default; STRENGTH=1 adds [strength] and [fracture] (Weibull flaws seeded
# by icgen --flaws, the continuity density) for a solid target, e.g. TARGET_KM=0.1 in the
# strength regime, and reports the largest fragment (`analyze clumps --max-damage 0.99`)
# beside the largest bound remnant. scan.sh runs it over impact energies.
# Each body is relaxed for RELAX_CROSSINGS sound-crossing times R / c (c = sqrt(A/rho0) =
# 3.14 km/s for basalt), damped over one crossing: pressure, not gravity, sets its structure
# (central pressure 2.5 MPa against A = 26.7 GPa), so its dynamical time (19 min) would be a
# needlessly long settling time (icgen's default of 8 t_dyn is ~600 crossings).
# With STRENGTH=1 the bodies are not relaxed: relaxation settles a fluid, and its kernel-sum
# density (up to 30% low near the surface) would be GPa of tension in a solid that starts
# from it; placed on their shells they start at the profile density and strength holds them.
# Knobs: PARTICLES (5000, target; the projectile gets the same particle mass),
#        TARGET_KM (50), PROJECTILE_KM (12), SPEED_KMS (3), ANGLE (45),
#        T_END (600 s x TARGET_KM / 50: the same number of crossing times), RELAX_CROSSINGS (5),
#        STRENGTH (0), OUT
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-5000}
TARGET_KM=${TARGET_KM:-50}
PROJECTILE_KM=${PROJECTILE_KM:-12}
STRENGTH=${STRENGTH:-0}
SPEED_KMS=${SPEED_KMS:-3}
ANGLE=${ANGLE:-45}
T_END=${T_END:-$(awk -v r="$TARGET_KM" 'BEGIN { printf "%.6g", 600 * r / 50 }')}
RELAX_CROSSINGS=${RELAX_CROSSINGS:-5}
OUT=${OUT:-$PWD/planetesimal_out}
mkdir -p "$OUT"
start=$SECONDS
np=$(awk -v n="$PARTICLES" -v r="$PROJECTILE_KM" -v R="$TARGET_KM" 'BEGIN { k = int(n * (r / R) ^ 3 + 0.5); print (k < 20 ? 20 : k) }')
# Relaxation in units of the dynamical time sqrt(R^3 / (G M)) = sqrt(3 / (4 pi G rho)).
relax() {  # radius_km -> "--relax-time T --relax-damping D"
  awk -v r="$1" -v k="$RELAX_CROSSINGS" 'BEGIN {
    tdyn = sqrt(3 / (4 * 3.141592653589793 * 6.674e-11 * 2700)); cross = r * 1e3 / 3145
    printf "--relax-time %.6g --relax-damping %.6g", k * cross / tdyn, cross / tdyn }'
}
settle() {  # radius_km -> how each body is made ready: relaxed (fluid) or flawed (solid)
  if [ "$STRENGTH" = 1 ]; then echo "--flaws"; else echo "--relax $(relax "$1") --quiet"; fi
}
scene="$here/scene.toml"
solid=()
outputs=()  # the scene's snapshot and checkpoint intervals are the 50 km target's
if [ "$TARGET_KM" != 50 ]; then
  outputs=(--set "run.snapshot_every=$(awk -v t="$T_END" 'BEGIN { printf "%.6g", t / 10 }')"
           --set "run.checkpoint_every=$T_END")
fi
if [ "$STRENGTH" = 1 ]; then
  scene="$OUT/scene.toml"
  { cat "$here/scene.toml"; printf '\n[strength]\n\n[fracture]\n'; } > "$scene"
  solid=(--set hydro.density_estimate=continuity)
fi
# shellcheck disable=SC2046
"$ICGEN" body --radius "$TARGET_KM" --radius-unit km --layer basalt --particles "$PARTICLES" \
  $(settle "$TARGET_KM") -o "$OUT/target.h5" 2> "$OUT/target.log"
# shellcheck disable=SC2046
"$ICGEN" body --radius "$PROJECTILE_KM" --radius-unit km --layer basalt --particles "$np" \
  --seed 2 --flaw-seed 2 $(settle "$PROJECTILE_KM") -o "$OUT/projectile.h5" \
  2> "$OUT/projectile.log"
cat "$OUT/target.log" "$OUT/projectile.log" >&2
mass_of() { sed -n 's/.* M = \([0-9.e+-]*\) kg.*/\1/p' "$1" | head -n 1; }
M_t=$(mass_of "$OUT/target.log")
m_p=$(mass_of "$OUT/projectile.log")
"$ICGEN" impact --target "$OUT/target.h5" --impactor "$OUT/projectile.h5" --speed "$SPEED_KMS" \
  --speed-unit kms --angle "$ANGLE" --separation 1.5 -o - |
  "$SPHRUN" "$scene" --ic - --out "$OUT/run" --overwrite --set "run.t_end=$T_END" \
    "${outputs[@]}" "${solid[@]}"
last=$(ls "$OUT"/run/snapshot_*.h5 | sort | tail -n 1)
"$ANALYZE" remnants "$last" | tee "$OUT/remnants.tsv"
if [ "$STRENGTH" = 1 ]; then
  "$ANALYZE" clumps "$last" --max-damage 0.99 > "$OUT/fragments.tsv"
  awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "mass_fraction") c = i; next }
    NR == 2 { printf "planetesimal-disruption: largest fragment (particles with D <= 0.99, friends of friends) = %.3f of the mass\n", $c }' \
    "$OUT/fragments.tsv"
fi
QD=$("$here/benz_asphaug.sh" "$TARGET_KM")
awk -v Mt="$M_t" -v mp="$m_p" -v v="$SPEED_KMS" -v QD="$QD" -v R="$TARGET_KM" -F'\t' '
  NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "mass_fraction") c = i; next }
  NR == 2 { f = $c }
  END {
    Q = 0.5 * mp * (v * 1e3) ^ 2 / Mt
    printf "planetesimal-disruption: M_lr/M_tot = %.3f, Q = %.3g J/kg, Q/Q_D*(Benz & Asphaug 1999, basalt 3 km/s, R = %s km: %.3g J/kg) = %.2f\n", f, Q, R, QD, Q / QD
  }' "$OUT/remnants.tsv"
echo "planetesimal-disruption: done in $((SECONDS - start)) s" >&2
