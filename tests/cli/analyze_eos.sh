#!/usr/bin/env bash
# analyze eos: header, row count, a known Tillotson value, bad-grid and unknown-material errors.
set -euo pipefail
ANALYZE=${ANALYZE:-analyze}
out=$("$ANALYZE" eos granite --rho 2000:4000:3 --u 0:2e6:5)
[ "$(printf '%s\n' "$out" | head -1)" = "rho,u,P,c,T,s" ] || { echo "bad header"; exit 1; }
rows=$(printf '%s\n' "$out" | tail -n +2 | wc -l)
[ "$rows" -eq 15 ] || { echo "expected 15 rows, got $rows"; exit 1; }
# A known value: granite (ID 101) at rho = 3000, u = 0, from Melosh (1989) eq. AII-1:
# P = A mu + B mu^2 with mu = 3000/2680 - 1 (a, b terms vanish at u = 0).
out2=$("$ANALYZE" eos 101 --rho 3000:3000:1 --u 0:0:1)
P=$(printf '%s\n' "$out2" | tail -1 | cut -d, -f3)
"${PYTHON:-python3}" - "$P" <<'PY'
import sys
P = float(sys.argv[1]); mu = 3000/2680 - 1; ref = 1.8e10*mu + 1.8e10*mu*mu
assert abs(P/ref - 1) < 1e-10, (P, ref)
PY
# At least 10 significant digits.
digits=$(printf '%s\n' "$out2" | tail -1 | cut -d, -f3 | sed 's/e.*//; s/[-.]//g' | sed 's/^0*//')
[ ${#digits} -ge 10 ] || { echo "only ${#digits} digits in $P"; exit 1; }
# Log grid and ideal gas by name.
"$ANALYZE" eos ideal_gas --rho 1:100:3 --u 1e3:1e6:4 --log | tail -n +2 | wc -l | grep -qx 12
# Errors: bad grid -> exit 1 naming the option and value; unknown material -> exit 1.
set +e
err=$("$ANALYZE" eos granite --rho 1:2 --u 0:1:2 2>&1 >/dev/null); rc=$?
set -e
{ [ $rc -eq 1 ] || [ $rc -eq 2 ]; } || { echo "bad grid: exit $rc"; exit 1; }
printf '%s\n' "$err" | grep -q -- "--rho" || { echo "message lacks the option: $err"; exit 1; }
printf '%s\n' "$err" | grep -q "1:2" || { echo "message lacks the value: $err"; exit 1; }
set +e
err=$("$ANALYZE" eos unobtainium --rho 1:2:2 --u 0:1:2 2>&1 >/dev/null); rc=$?
set -e
[ $rc -eq 1 ] || { echo "unknown material: exit $rc"; exit 1; }
printf '%s\n' "$err" | grep -q "unobtainium" || { echo "message: $err"; exit 1; }
set +e
"$ANALYZE" eos forsterite --rho 1:2:2 --u 0:1:2 >/dev/null 2>&1; rc=$?
set -e
[ $rc -eq 1 ] || { echo "table material without --table: exit $rc"; exit 1; }
# u below the material's floor is refused (ideal gas: 0); Tillotson takes u < 0 above
# -E0 eta^2/2 (granite E0 = 1.6e7 J/kg: -8e6 at rho0).
set +e
err=$("$ANALYZE" eos ideal_gas --rho 1:1:1 --u -5:1:2 2>&1 >/dev/null); rc=$?
set -e
[ "$rc" -eq 1 ] && echo "$err" | grep -q "below the floor of ideal_gas" \
  || { echo "negative u for an ideal gas accepted: rc $rc, '$err'" >&2; exit 1; }
"$ANALYZE" eos granite --rho 2680:2680:1 --u -1e6:0:2 | tail -n +2 | wc -l | grep -qx 2
set +e
err=$("$ANALYZE" eos granite --rho 2680:2680:1 --u -9e6:0:2 2>&1 >/dev/null); rc=$?
set -e
[ "$rc" -eq 1 ] && echo "$err" | grep -q "below the floor of granite there (-8e+06 J/kg" \
  || { echo "u below Tillotson's floor accepted: rc $rc, '$err'" >&2; exit 1; }
echo "analyze eos: ok"
