#!/usr/bin/env bash
# Planetesimal disruption: a 100 km diameter basalt target (radius 50 km, relaxed by icgen)
# hit by a smaller basalt projectile (radius PROJECTILE_KM, default 12 km) at 3 km/s and 45
# degrees. Prints the largest bound remnant's mass fraction M_lr / M_tot and the specific
# impact energy Q = (1/2) m_p v^2 / M_t (J/kg), against Benz & Asphaug (1999)'s basalt Q_D*
# at 3 km/s for this target radius (1.05e5 J/kg: benz_asphaug.sh beside this script).
# Hydrodynamics only (no strength or fracture). scan.sh runs it over impact energies.
# Each body is relaxed for RELAX_CROSSINGS sound-crossing times R / c (c = sqrt(A/rho0) =
# 3.14 km/s for basalt), damped over one crossing: pressure, not gravity, sets its structure
# (central pressure 2.5 MPa against A = 26.7 GPa), so its dynamical time (19 min) would be a
# needlessly long settling time (icgen's default of 8 t_dyn is ~600 crossings).
# Knobs: PARTICLES (5000, target; the projectile gets the same particle mass),
#        PROJECTILE_KM (12), SPEED_KMS (3), ANGLE (45), T_END (600 s), RELAX_CROSSINGS (5),
#        OUT
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-5000}
PROJECTILE_KM=${PROJECTILE_KM:-12}
SPEED_KMS=${SPEED_KMS:-3}
ANGLE=${ANGLE:-45}
T_END=${T_END:-600}
RELAX_CROSSINGS=${RELAX_CROSSINGS:-5}
OUT=${OUT:-$PWD/planetesimal_out}
mkdir -p "$OUT"
start=$SECONDS
np=$(awk -v n="$PARTICLES" -v r="$PROJECTILE_KM" 'BEGIN { k = int(n * (r / 50) ^ 3 + 0.5); print (k < 20 ? 20 : k) }')
# Relaxation in units of the dynamical time sqrt(R^3 / (G M)) = sqrt(3 / (4 pi G rho)).
relax() {  # radius_km -> "--relax-time T --relax-damping D"
  awk -v r="$1" -v k="$RELAX_CROSSINGS" 'BEGIN {
    tdyn = sqrt(3 / (4 * 3.141592653589793 * 6.674e-11 * 2700)); cross = r * 1e3 / 3145
    printf "--relax-time %.6g --relax-damping %.6g", k * cross / tdyn, cross / tdyn }'
}
# shellcheck disable=SC2046
"$ICGEN" body --radius 50 --radius-unit km --layer basalt --particles "$PARTICLES" \
  --relax $(relax 50) --quiet -o "$OUT/target.h5" 2> "$OUT/target.log"
# shellcheck disable=SC2046
"$ICGEN" body --radius "$PROJECTILE_KM" --radius-unit km --layer basalt --particles "$np" \
  --seed 2 --relax $(relax "$PROJECTILE_KM") --quiet -o "$OUT/projectile.h5" \
  2> "$OUT/projectile.log"
cat "$OUT/target.log" "$OUT/projectile.log" >&2
mass_of() { sed -n 's/.* M = \([0-9.e+-]*\) kg.*/\1/p' "$1" | head -n 1; }
M_t=$(mass_of "$OUT/target.log")
m_p=$(mass_of "$OUT/projectile.log")
"$ICGEN" impact --target "$OUT/target.h5" --impactor "$OUT/projectile.h5" --speed "$SPEED_KMS" \
  --speed-unit kms --angle "$ANGLE" --separation 1.5 -o - |
  "$SPHRUN" "$here/scene.toml" --ic - --out "$OUT/run" --overwrite --set "run.t_end=$T_END"
last=$(ls "$OUT"/run/snapshot_*.h5 | sort | tail -n 1)
"$ANALYZE" remnants "$last" | tee "$OUT/remnants.tsv"
QD=$("$here/benz_asphaug.sh" 50)
awk -v Mt="$M_t" -v mp="$m_p" -v v="$SPEED_KMS" -v QD="$QD" -F'\t' '
  NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "mass_fraction") c = i; next }
  NR == 2 { f = $c }
  END {
    Q = 0.5 * mp * (v * 1e3) ^ 2 / Mt
    printf "planetesimal-disruption: M_lr/M_tot = %.3f, Q = %.3g J/kg, Q/Q_D*(Benz & Asphaug 1999, basalt 3 km/s, R = 50 km: %.3g J/kg) = %.2f\n", f, Q, QD, Q / QD
  }' "$OUT/remnants.tsv"
echo "planetesimal-disruption: done in $((SECONDS - start)) s" >&2
