#!/usr/bin/env bash
# samples/comet-on-ice/run.sh end to end at a small size (10000 target particles, 156 in the
# projectile, 2 s after contact; ~20 s): icgen body x2 (ice at 100 K, relaxed) -> icgen impact
# -> sphrun with [run] track_peak_pressure -> peak_pressure.py (table and map) and analyze
# image. Checks that the outputs exist and make sense:
#  - every snapshot carries PeakPressures, >= 0 (Tillotson's pressure floor is 0) and >= the
#    snapshot's Pressures, and no particle's peak decreases from one snapshot to the next;
#  - the peak pressures against the planar impact approximation, computed below: ice on ice at
#    speed v is symmetric, so the particle velocity is v/2 and the shocked state lies on the
#    Tillotson ice Hugoniot (SWIFT's set, ID 104; P = rho0 U_s u_p, e - e0 = u_p^2/2,
#    rho0 U_s = rho (U_s - u_p)), solved here: P = 81 GPa for the full 11 km/s, 47 GPa for the
#    normal component at 45 degrees (v cos 45). In an oblique impact the peak shock pressure
#    follows the normal component (Pierazzo & Melosh 2000, Icarus 145, 252), and no state can
#    exceed the head-on planar one, so:
#      * the highest peak lies in [P_n / 2, P_full] = [23.5, 81] GPa: the top is the planar
#        bound; the bottom allows SPH's smearing of the shock over ~2h, which at 156 projectile
#        particles (h ~ R_p / 3) keeps the peak below P_n (measured: 31, 42, 51, 56 GPa at 47,
#        156, 469, 1563 projectile particles: 0.66 to 1.19 P_n, converging from below);
#      * no mass above 100 GPa (> P_full), projectile or target;
#      * part of the projectile reaches P_n / 2 (the 23 GPa row): at least 5% of its mass, 8
#        particles, so that the top value is a shocked region and not one particle (measured 23%;
#        32% at 469);
#  - the thresholds table has one row per threshold, masses that do not increase with the
#    threshold (projectile and target), the highest threshold's mass <= the lowest's, and
#    projectile fractions in [0, 1] with some projectile mass above 1 GPa.
set -euo pipefail
source "${SRC_DIR:?}/tests/support/sample_env.sh"
PYTHON=${PYTHON:-/usr/bin/python3}
PARTICLES=10000 T_AFTER=2 OUT="$work/out" PYTHON="$PYTHON" \
  bash "$SRC_DIR/samples/comet-on-ice/run.sh" > "$work/stdout.txt" 2> "$work/stderr.txt" ||
  { cat "$work/stderr.txt" >&2; exit 1; }
cat "$work/stdout.txt"
for f in ic.h5 run/snapshot_0000.h5 run/diagnostics.tsv thresholds.tsv peak_pressure.png \
         peak_slice.png; do
  [ -s "$work/out/$f" ] || { echo "missing $f" >&2; exit 1; }
done
"$PYTHON" - "$work/out" <<'EOF'
import glob
import sys

import h5py
import numpy as np

out = sys.argv[1]
previous = None
for path in sorted(glob.glob(out + "/run/snapshot_*.h5")):
    with h5py.File(path, "r") as f:
        g = f["PartType0"]
        if "PeakPressures" not in g:
            sys.exit(f"{path}: no PeakPressures")
        order = np.argsort(g["ParticleIDs"][:])
        peak, P = g["PeakPressures"][:][order], g["Pressures"][:][order]
    if not (peak >= 0).all():
        sys.exit(f"{path}: negative peak pressure {peak.min()}")
    if not (peak >= P).all():
        sys.exit(f"{path}: peak below the pressure")
    if previous is not None and not (peak >= previous).all():
        sys.exit(f"{path}: a peak pressure decreased")
    previous = peak
# The planar impedance match of ice on ice on the Tillotson Hugoniot: the shocked states are
# compressed (rho > rho0), where Tillotson takes its condensed form at any energy (Melosh 1989;
# SWIFT's tillotson.h). SWIFT's ice: VALIDATION.md's table, ID 104; e0 = c_v T at 100 K.
rho0, a, b, A, B, E0, c_v = 1293.0, 0.3, 0.1, 1.07e10, 6.5e10, 1.0e7, 2093.0
e0 = c_v * 100.0


def hugoniot_pressure(v):
    u_p = v / 2

    def mismatch(eta):  # Tillotson P at the jump's energy minus the momentum jump's P
        mu, e = eta - 1, e0 + u_p**2 / 2
        P = (a + b / (e / (E0 * eta**2) + 1)) * rho0 * eta * e + A * mu + B * mu**2
        return P - rho0 * u_p**2 / (1 - 1 / eta)

    lo, hi = 1.0001, 10.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if (mismatch(mid) > 0) == (mismatch(lo) > 0) else (lo, mid)
    eta = 0.5 * (lo + hi)
    return rho0 * u_p**2 / (1 - 1 / eta) / 1e9


P_full, P_n = hugoniot_pressure(11e3), hugoniot_pressure(11e3 * np.cos(np.pi / 4))
top = previous.max() / 1e9
if not P_n / 2 <= top <= P_full:
    sys.exit(f"highest peak pressure {top:.3g} GPa outside [P_n/2, P_full] = "
             f"[{P_n / 2:.3g}, {P_full:.3g}] GPa (planar impedance match)")
rows = [l.rstrip("\n").split("\t") for l in open(out + "/thresholds.tsv")]
header, rows = rows[0], [[float(x) for x in r] for r in rows[1:]]
if header[:6] != ["threshold_GPa", "projectile_mass", "projectile_fraction", "target_mass",
                  "target_per_projectile_mass", "target_growth"]:
    sys.exit(f"thresholds.tsv header: {header}")
if [r[0] for r in rows] != [1, 5, 10, 23, 50, 100]:
    sys.exit(f"thresholds: {[r[0] for r in rows]}")
for col in (1, 3):
    masses = [r[col] for r in rows]
    if any(b > a for a, b in zip(masses, masses[1:])) or masses[-1] > masses[0]:
        sys.exit(f"{header[col]} increases with the threshold: {masses}")
if not all(0 <= r[2] <= 1 for r in rows) or not rows[0][2] > 0:
    sys.exit(f"projectile fractions: {[r[2] for r in rows]}")
if rows[-1][1] != 0 or rows[-1][3] != 0:
    sys.exit(f"mass above 100 GPa > P_full = {P_full:.3g} GPa: {rows[-1]}")
if not rows[3][2] >= 0.05:
    sys.exit(f"projectile fraction above 23 GPa ~ P_n/2: {rows[3][2]:.3f} < 0.05")
print(f"comet_on_ice_sample: planar impedance match {P_n:.3g} GPa (normal), {P_full:.3g} (full)")
print(f"comet_on_ice_sample: highest peak {top:.3g} GPa; above 23 GPa {rows[3][2]:.3f} of the "
      f"projectile; above 1 GPa: projectile "
      f"{rows[0][2]:.3f}, target {rows[0][4]:.3f} projectile masses")
EOF
