#!/usr/bin/env bash
# Comet on ice (the seed's Fig. 4, after Sekine et al. 2011): a 10 km diameter ice body hits an
# ice target at 11 km/s and 45 degrees; each particle's peak pressure is tracked
# ([run] track_peak_pressure in scene.toml) and mapped, and the mass that went above given
# pressures is tabulated (10 and 23 GPa: where ammonia ice starts to decompose and is fully
# decomposed into N2, the seed's sec. 5.3).
# The target stands for an icy surface (Titan's in the seed): a sphere of TARGET_KM radius,
# 4 projectile radii by default, so that the strong shock (>~ 5 GPa) stays inside it; at
# lower pressures the finite target truncates the count (see target_growth in the table).
# Tillotson ice is SWIFT's set (ID 104, rho0 = 1293 kg/m^3); both bodies at 100 K (Titan's
# surface is 94 K): the default 300 K of icgen is above melting, and much hotter ice lands on
# the EOS's vapour branch, which icgen warns about and this script refuses. Hydrodynamics only
# (no strength), no self-gravity (negligible here, see scene.toml).
# Each body is relaxed for RELAX_CROSSINGS sound-crossing times R / c (c = sqrt(A/rho0) =
# 2.88 km/s) with damping over one crossing: its dynamical time (~28 min) is irrelevant here
# (icgen's RMS-speed criterion, < 1% of the ~17 m/s escape speed, then says little: the
# speeds to compare with are c and 11 km/s). Relaxed, the bodies start stress-free (P = 0:
# no tension in Tillotson here); RELAX_CROSSINGS=0 skips it (icgen's shells then start with
# pressures up to ~0.06 GPa, below the thresholds) and saves most of the set-up time.
# Outputs in $OUT:
#   run/                 snapshots (PeakPressures in each) and diagnostics
#   thresholds.tsv       mass above each threshold, projectile and target (peak_pressure.py)
#   peak_pressure.png    peak pressure in the impact plane at pre-impact positions (as the
#                        seed's Fig. 4a) and at the end, log colour (peak_pressure.py)
#   peak_slice.png       cross-section from `analyze image --field PeakPressures --slice centre`
# Knobs (environment):
#   PARTICLES (30000)    target particles; the projectile gets the same particle mass
#   PROJECTILE_KM (5)    projectile radius   TARGET_KM (20)  target radius
#   SPEED_KMS (11)  ANGLE (45)  T_AFTER (6, simulated seconds after contact)
#   TEMPERATURE (100 K)  RELAX_CROSSINGS (3)  THRESHOLDS ("1 5 10 23 50 100", GPa)
#   OUT (./comet_on_ice_out)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-30000}
PROJECTILE_KM=${PROJECTILE_KM:-5}
TARGET_KM=${TARGET_KM:-20}
SPEED_KMS=${SPEED_KMS:-11}
ANGLE=${ANGLE:-45}
T_AFTER=${T_AFTER:-6}
TEMPERATURE=${TEMPERATURE:-100}
RELAX_CROSSINGS=${RELAX_CROSSINGS:-3}
THRESHOLDS=${THRESHOLDS:-"1 5 10 23 50 100"}
OUT=${OUT:-$PWD/comet_on_ice_out}
PYTHON=${PYTHON:-/usr/bin/python3}
mkdir -p "$OUT"
start=$SECONDS
np=$(awk -v n="$PARTICLES" -v r="$PROJECTILE_KM" -v R="$TARGET_KM" \
  'BEGIN { k = int(n * (r / R) ^ 3 + 0.5); print (k < 20 ? 20 : k) }')
# Relaxation in units of the dynamical time sqrt(R^3 / (G M)) = sqrt(3 / (4 pi G rho)).
relax() {  # radius_km -> "--relax --relax-time T --relax-damping D" (nothing for 0 crossings)
  awk -v r="$1" -v k="$RELAX_CROSSINGS" 'BEGIN {
    if (k == 0) exit
    tdyn = sqrt(3 / (4 * 3.141592653589793 * 6.674e-11 * 1280)); cross = r * 1e3 / 2877
    printf "--relax --relax-time %.6g --relax-damping %.6g", k * cross / tdyn, cross / tdyn }'
}
body=(--layer ice --surface-temperature "$TEMPERATURE" --quiet)
# shellcheck disable=SC2046
"$ICGEN" body --radius "$TARGET_KM" --radius-unit km "${body[@]}" $(relax "$TARGET_KM") \
  --particles "$PARTICLES" --seed 1 -o "$OUT/target.h5" 2> "$OUT/target.log"
# shellcheck disable=SC2046
"$ICGEN" body --radius "$PROJECTILE_KM" --radius-unit km "${body[@]}" $(relax "$PROJECTILE_KM") \
  --particles "$np" --seed 2 -o "$OUT/projectile.h5" 2> "$OUT/projectile.log"
cat "$OUT/target.log" "$OUT/projectile.log" >&2
if grep -q "warning" "$OUT/target.log" "$OUT/projectile.log"; then
  echo "comet-on-ice: icgen warned about the ice profile (above); at TEMPERATURE=$TEMPERATURE K" \
    "the ice is not condensed: lower TEMPERATURE" >&2
  exit 1
fi
# Start with the surfaces 15% of R_t + R_p apart (3.75 km: about one kernel support H at the
# default size): no kernel overlap at t = 0, little run time before contact.
"$ICGEN" impact --target "$OUT/target.h5" --impactor "$OUT/projectile.h5" --speed "$SPEED_KMS" \
  --speed-unit kms --angle "$ANGLE" --separation 1.15 -o "$OUT/ic.h5" 2> "$OUT/impact.log"
cat "$OUT/impact.log" >&2
contact=$(sed -n 's/.*contact after \([0-9.e+-]*\) s.*/\1/p' "$OUT/impact.log" | head -n 1)
t_end=$(awk -v c="$contact" -v t="$T_AFTER" 'BEGIN { printf "%.6g", c + t }')
echo "comet-on-ice: bodies and impact set-up in $((SECONDS - start)) s; contact at $contact s," \
  "run to $t_end s" >&2
"$SPHRUN" "$here/scene.toml" --ic "$OUT/ic.h5" --out "$OUT/run" --overwrite --set "run.t_end=$t_end"
last=$(ls "$OUT"/run/snapshot_*.h5 | sort | tail -n 1)
"$PYTHON" "$here/peak_pressure.py" "$OUT/run" "$OUT/ic.h5" "$THRESHOLDS" "$OUT/peak_pressure.png" |
  tee "$OUT/thresholds.tsv"
"$ANALYZE" image "$last" --field PeakPressures --projection xy --slice centre -o "$OUT/peak_slice.png"
echo "comet-on-ice: done in $((SECONDS - start)) s; table $OUT/thresholds.tsv, maps" \
  "$OUT/peak_pressure.png and $OUT/peak_slice.png" >&2
