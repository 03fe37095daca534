#!/usr/bin/env bash
# samples/planetesimal-disruption/scan.sh (and run.sh under it) end to end at a small size:
# three projectile radii (9, 15, 22 km: Q = 0.25, 1.16, 3.7 times Benz & Asphaug's Q_D*) into a
# 1000-particle basalt target, 300 s each (~30 s in all). Asserts the physics of the scan:
#  - M_lr/M_tot falls strictly from each impact energy to the next (the steps in Q are 4.6x and
#    3.2x; measured 0.915, 0.598, 0.029) and crosses 0.5: the runs bracket Q_D*;
#  - Q_D*, interpolated here from scan.tsv to M_lr/M_tot = 0.5 linearly in log Q (and equal to
#    what scan.sh prints, to its 3 digits), lies within a factor 2 of Benz & Asphaug (1999)'s
#    basalt Q_D* at 3 km/s for R = 50 km (benz_asphaug.sh: 1.045e5 J/kg), i.e. in [0.5, 2]
#    times it. The band is the resolution dependence the seed reports (sec. 5.1: SPH's Q_D* falls
#    by about 2x between 5e4 and 5e6 particles, Genda et al. 2015), which at 1000 particles is
#    the largest known error; the strength and fracture that Benz & Asphaug had and this scheme
#    lacks matter little at 50 km (their strength term is ~1e-4 of Q_D* there). Measured: 1.41x
#    at 1000 particles (1.78x at 500, 1.00x at 2000: falling with resolution, as the seed says).
#    So is the Leinhardt & Stewart (2012) fit scan.sh prints (1.44x).
# A remnant search that reported every run as one remnant (M_lr/M_tot = 1) fails the first two.
set -euo pipefail
source "${SRC_DIR:?}/tests/support/sample_env.sh"
QD_BA=$(bash "$SRC_DIR/samples/planetesimal-disruption/benz_asphaug.sh" 50)
[ "$QD_BA" = 104502 ] || { echo "benz_asphaug.sh 50 gives $QD_BA, not 104502 J/kg" >&2; exit 1; }
RADII="9 15 22" PARTICLES=1000 T_END=300 OUT="$work/out" \
  bash "$SRC_DIR/samples/planetesimal-disruption/scan.sh" > "$work/stdout.txt" 2> "$work/stderr.txt" ||
  { cat "$work/stderr.txt" >&2; exit 1; }
cat "$work/stdout.txt"
[ -s "$work/out/scan.tsv" ] || { echo "missing scan.tsv" >&2; exit 1; }
printed() {  # the ratio to Benz & Asphaug that scan.sh prints on the line matching $1
  sed -n "s/.*$1.* = \([0-9.e+-]*\) J\/kg = \([0-9.]*\) x Benz & Asphaug.*/\2/p" "$work/stdout.txt"
}
interp_printed=$(printed "interpolated")
fit_printed=$(printed "Leinhardt & Stewart")
[ -n "$interp_printed" ] || { echo "no interpolated Q_D* printed" >&2; exit 1; }
[ -n "$fit_printed" ] || { echo "no fitted Q_D* printed" >&2; exit 1; }
awk -F'\t' -v QD="$QD_BA" -v interp_printed="$interp_printed" -v fit_printed="$fit_printed" '
  NR == 1 { if ($1 != "projectile_km" || $2 != "Q" || $4 != "M_lr_over_M_tot") exit 1; next }
  { Q[NR - 1] = $2; f[NR - 1] = $4; n = NR - 1 }
  END {
    if (n != 3) { print "expected 3 rows, got " n; exit 1 }
    for (i = 2; i <= n; ++i) {
      if (!(Q[i] > Q[i - 1])) { print "Q does not grow with the projectile: " Q[i - 1] " -> " Q[i]; exit 1 }
      if (!(f[i] < f[i - 1])) { print "M_lr/M_tot does not fall with Q: " f[i - 1] " -> " f[i]; exit 1 }
    }
    if (!(f[1] > 0.5 && f[n] < 0.5)) { print "M_lr/M_tot = 0.5 not bracketed: " f[1] " .. " f[n]; exit 1 }
    for (i = 1; i < n; ++i)
      if (f[i] >= 0.5 && f[i + 1] < 0.5) {
        qd = exp(log(Q[i]) + (0.5 - f[i]) / (f[i + 1] - f[i]) * (log(Q[i + 1]) - log(Q[i])))
        break
      }
    ratio = qd / QD
    printf "qd_scan_sample: Q_D* = %.3g J/kg = %.2f x Benz & Asphaug (band [0.5, 2]); fit %.2f x\n", qd, ratio, fit_printed
    if (ratio < 0.5 || ratio > 2) { print "Q_D* outside [0.5, 2] x Benz & Asphaug"; exit 1 }
    if (fit_printed < 0.5 || fit_printed > 2) { print "fitted Q_D* outside [0.5, 2] x Benz & Asphaug"; exit 1 }
    if (sprintf("%.2f", ratio) != sprintf("%.2f", interp_printed)) {
      print "scan.sh prints " interp_printed " x, the table gives " ratio " x"; exit 1 }
  }' "$work/out/scan.tsv" || { echo "bad scan" >&2; exit 1; }
grep -q "Benz & Asphaug (1999) basalt, 3 km/s, R = 50 km: Q_D\* = 1.05e+05 J/kg" "$work/stdout.txt" ||
  { echo "no Benz & Asphaug line" >&2; exit 1; }
grep -q "gravity-regime estimate" "$work/stdout.txt" || { echo "no regime statement" >&2; exit 1; }
echo "qd_scan_sample: ok"
