#!/usr/bin/env bash
# Q_D* scan: runs run.sh (this folder) at several impact energies, by projectile radius at
# 3 km/s and 45 degrees, collects (Q, M_lr/M_tot) and estimates the catastrophic disruption
# threshold Q_D* (the Q that leaves M_lr/M_tot = 0.5) two ways:
#   - interpolation between the two runs that bracket M_lr/M_tot = 0.5, linear in log Q;
#   - a fit of Leinhardt & Stewart (2012)'s universal law M_lr/M_tot = 1 - Q/(2 Q_D*) to the
#     runs in its linear regime (M_lr/M_tot >= 0.1; below, super-catastrophic, it bends):
#     least squares through M_lr/M_tot = 1 at Q = 0, 1/(2 Q_D*) = sum Q (1-f) / sum Q^2.
#     Leinhardt & Stewart write it in the reduced-mass Q_R = Q (M_t/M_tot)^2 (0.85..1 here);
#     Q as Benz & Asphaug define it, (1/2) m_p v^2 / M_t, is kept throughout.
# and prints both against Benz & Asphaug (1999)'s basalt Q_D* at 3 km/s for R = 50 km
# (benz_asphaug.sh). This is hydrodynamics with self-gravity and no strength or fracture model,
# so the Q_D* here is a gravity-regime estimate: the target has no strength to overcome (at
# R = 50 km Benz & Asphaug's strength term is ~1e-4 of their Q_D*), but the fracture and
# friction that also shape the outcome there (Jutzi 2015) are absent too; and the default scan
# is coarse (2000 target particles, 20-170 in the projectile; results move with resolution,
# the seed's sec. 5.1).
# With STRENGTH=1 and a small TARGET_KM (e.g. 0.1: Benz & Asphaug's strength term is 83% of
# their Q_D* there) the scan is a strength-regime estimate with [strength] and [fracture]
# (run.sh says how the bodies are made); each run also reports its largest fragment.
# Knobs (environment):
#   PARTICLES (2000)             target particles per run (run.sh's knob)
#   TARGET_KM (50) STRENGTH (0)  passed to run.sh
#   RADII ("9 12 15 18 22")      projectile radii, km (Q/Q_D*(B&A) = 0.25-3.7); for another
#                                TARGET_KM, by default the radii of Q/Q_D*(B&A) = 0.25, 0.5,
#                                1, 2, 3.7 at SPEED_KMS
#   SPEED_KMS (3) ANGLE (45) T_END (run.sh's) RELAX_CROSSINGS (5)   passed to run.sh
#   OUT (./qd_scan_out)          one folder per radius, scan.tsv
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PARTICLES=${PARTICLES:-2000}
export TARGET_KM=${TARGET_KM:-50} STRENGTH=${STRENGTH:-0}
export SPEED_KMS=${SPEED_KMS:-3} ANGLE=${ANGLE:-45}
if [ -n "${T_END:-}" ]; then export T_END; fi  # else run.sh's: 600 s x TARGET_KM / 50
export RELAX_CROSSINGS=${RELAX_CROSSINGS:-5} PARTICLES
OUT=${OUT:-$PWD/qd_scan_out}
mkdir -p "$OUT"
start=$SECONDS
QD_BA=$("$here/benz_asphaug.sh" "$TARGET_KM")
if [ -z "${RADII:-}" ]; then
  if [ "$TARGET_KM" = 50 ]; then
    RADII="9 12 15 18 22"
  else  # Q = (1/2) (r/R)^3 v^2  ->  r = R (2 Q / v^2)^(1/3)
    RADII=$(awk -v R="$TARGET_KM" -v QD="$QD_BA" -v v="$SPEED_KMS" 'BEGIN {
      n = split("0.25 0.5 1 2 3.7", k, " ")
      for (i = 1; i <= n; ++i) printf "%s%.4g", (i > 1 ? " " : ""), R * (2 * k[i] * QD / (v * 1e3) ^ 2) ^ (1 / 3) }')
  fi
fi
table="$OUT/scan.tsv"
printf "projectile_km\tQ\tQ_over_QD_BA\tM_lr_over_M_tot\twall_s\n" > "$table"
for r in $RADII; do
  t0=$SECONDS
  echo "qd-scan: projectile radius $r km ..." >&2
  log="$OUT/r${r}km.log"
  if ! PROJECTILE_KM="$r" OUT="$OUT/r${r}km" "$here/run.sh" > "$log" 2>&1; then
    echo "qd-scan: the run at $r km failed; its log: $log" >&2
    tail -n 5 "$log" >&2
    exit 1
  fi
  line=$(grep "^planetesimal-disruption: M_lr/M_tot" "$log" | tail -n 1)
  f=$(echo "$line" | sed -n 's/.*M_lr\/M_tot = \([0-9.e+-]*\),.*/\1/p')
  Q=$(echo "$line" | sed -n 's/.* Q = \([0-9.e+-]*\) J\/kg.*/\1/p')
  if [ -z "$f" ] || [ -z "$Q" ]; then echo "qd-scan: no result in $log" >&2; exit 1; fi
  awk -v r="$r" -v Q="$Q" -v QD="$QD_BA" -v f="$f" -v w="$((SECONDS - t0))" \
    'BEGIN { printf "%s\t%.4g\t%.3f\t%.4f\t%d\n", r, Q, Q / QD, f, w }' >> "$table"
  echo "qd-scan: $r km: Q = $Q J/kg, M_lr/M_tot = $f ($((SECONDS - t0)) s)" >&2
  grep "largest fragment" "$log" >&2 || true
done
cat "$table"
sort -t $'\t' -k2,2g <(tail -n +2 "$table") | awk -F'\t' -v QD="$QD_BA" -v R="$TARGET_KM" \
  -v solid="$STRENGTH" -v secs="$((SECONDS - start))" '
  { Q[NR] = $2; f[NR] = $4; n = NR }
  END {
    interp = ""
    for (i = 1; i < n; ++i)
      if ((f[i] - 0.5) * (f[i + 1] - 0.5) <= 0 && f[i] != f[i + 1]) {
        lq = log(Q[i]) + (0.5 - f[i]) / (f[i + 1] - f[i]) * (log(Q[i + 1]) - log(Q[i]))
        interp = exp(lq); break
      }
    sqf = 0; sqq = 0; used = 0
    for (i = 1; i <= n; ++i)
      if (f[i] >= 0.1) { sqf += Q[i] * (1 - f[i]); sqq += Q[i] * Q[i]; ++used }
    printf "qd-scan: Benz & Asphaug (1999) basalt, 3 km/s, R = %s km: Q_D* = %.3g J/kg\n", R, QD
    if (interp != "")
      printf "qd-scan: Q_D* (interpolated to M_lr/M_tot = 0.5, linear in log Q) = %.3g J/kg = %.2f x Benz & Asphaug\n", interp, interp / QD
    else
      printf "qd-scan: M_lr/M_tot = 0.5 is not bracketed by the runs: widen RADII\n"
    if (used > 0 && sqf > 0)
      printf "qd-scan: Q_D* (Leinhardt & Stewart 2012 law fitted to %d runs with M_lr/M_tot >= 0.1) = %.3g J/kg = %.2f x Benz & Asphaug\n", used, sqq / (2 * sqf), sqq / (2 * sqf) / QD
    else
      printf "qd-scan: no run in the linear regime (M_lr/M_tot >= 0.1 and < 1) to fit\n"
    if (solid == 1)
      printf "qd-scan: with [strength] and [fracture]; %d runs in %d s\n", n, secs
    else
      printf "qd-scan: hydrodynamics without strength or fracture: a gravity-regime estimate; %d runs in %d s\n", n, secs
  }'
