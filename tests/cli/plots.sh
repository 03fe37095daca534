#!/usr/bin/env bash
# The plots beside the tables (issue 24): icgen body --relax --plot, analyze profile --plot
# with an icgen profile as reference, analyze conservation --plot; each a PNG of the expected
# size drawn without a display, and the options' misuse refused with nothing written.
set -euo pipefail
: "${ICGEN:?}" "${ANALYZE:?}" "${PYTHON:?}"
unset DISPLAY
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
png_size() {  # png_size FILE -> "W H"
  "$PYTHON" -c "import sys, struct; b = open(sys.argv[1], 'rb').read(24); assert b[:8] == b'\x89PNG\r\n\x1a\n'; print(*struct.unpack('>II', b[16:24]))" "$1"
}

"$ICGEN" profile --mass 0.107 --layer iron:0.3 --layer granite -o prof.csv 2> /dev/null
"$ICGEN" body --mass 0.107 --layer iron:0.3 --layer granite --particles 800 --relax --quiet \
  --relax-time 2 --plot relax.png -o body.h5 2> /dev/null
[ "$(png_size relax.png)" = "900 540" ] || fail "relax.png is $(png_size relax.png)"
"$ANALYZE" profile body.h5 --bins 12 --plot prof.png --reference prof.csv > shells.csv
[ "$(png_size prof.png)" = "900 990" ] || fail "prof.png is $(png_size prof.png)"
head -1 shells.csv | grep -q ',rho_sph$' || fail "profile CSV lacks rho_sph"

mkdir run
printf 'step\ttime\tdt\tE_kin\tE_int\tE_pot\tE_tot\tp_x\tp_y\tp_z\tL_x\tL_y\tL_z\twall_s\tupdates_per_s\n' > run/diagnostics.tsv
for k in 0 1 2 3 4 5; do
  printf '%d\t%d\t10\t1e30\t2e30\t-5e30\t%s\t%s\t0\t0\t0\t0\t1e35\t%d\t1e6\n' \
    "$k" $((10 * k)) "-2e30" "${k}e20" "$k" >> run/diagnostics.tsv
done
"$ANALYZE" conservation run --plot cons.png > /dev/null
[ "$(png_size cons.png)" = "900 1055" ] || fail "cons.png is $(png_size cons.png)"

expect_error() {  # expect_error TEXT COMMAND...
  local text=$1; shift
  set +e; "$@" > /dev/null 2> err.txt; local rc=$?; set -e
  [ "$rc" -ne 0 ] || fail "$* succeeded"
  grep -q -- "$text" err.txt || fail "$*: message lacks '$text': $(cat err.txt)"
}
expect_error "--reference" "$ANALYZE" profile body.h5 --reference prof.csv
expect_error "--relax" "$ICGEN" body --mass 0.107 --layer iron:0.3 --layer granite --particles 200 --plot p.png -o b2.h5
expect_error "--plot" "$ANALYZE" conservation run --plot -
expect_error "nope.csv" "$ANALYZE" profile body.h5 --plot p.png --reference nope.csv
[ ! -e p.png ] && [ ! -e b2.h5 ] || fail "output left behind after an error"
echo "plots: ok"
