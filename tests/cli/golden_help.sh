#!/usr/bin/env bash
# Golden-output tests (deal.II style): each program's and subcommand's --help, and the header
# lines of the tables they print, must match the stored text in tests/golden/, so that the
# command-line interface does not drift unnoticed. After an intended change, regenerate with
#   UPDATE_GOLDEN=1 ICGEN=... SPHRUN=... ANALYZE=... bash tests/cli/golden_help.sh
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${ANALYZE:?}" "${SRC_DIR:?}"
golden="$SRC_DIR/tests/golden"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
check() {  # name command...
  local name=$1; shift
  # Help texts name the program by its path: keep only its name.
  local prefix=""
  case "$1" in */*) prefix="$(dirname "$1")/" ;; esac
  if [ -n "$prefix" ]; then
    "$@" 2>&1 | sed -e "s|$prefix||g" > "$work/$name.txt" || true
  else
    "$@" > "$work/$name.txt" 2>&1 || true
  fi
  if [ "${UPDATE_GOLDEN:-0}" = 1 ]; then
    cp "$work/$name.txt" "$golden/$name.txt"
  elif ! diff -u "$golden/$name.txt" "$work/$name.txt"; then
    echo "golden output differs: $name" >&2
    status=1
  fi
}
check sphrun_help "$SPHRUN" --help
check icgen_help "$ICGEN" --help
check analyze_help "$ANALYZE" --help
for sub in $("$ICGEN" --help | awk '/^Subcommands:/{f=1;next} f && NF {print $1}'); do
  check "icgen_${sub}_help" "$ICGEN" "$sub" --help
done
for sub in $("$ANALYZE" --help | awk '/^Subcommands:/{f=1;next} f && NF {print $1}'); do
  check "analyze_${sub}_help" "$ANALYZE" "$sub" --help
done
# Table headers: the column contract of PRODUCT.md.
"$ICGEN" profile --mass 0.01 --mass-unit earth --layer granite -o "$work/p.csv" 2>/dev/null
head -1 "$work/p.csv" > "$work/p_head"
check profile_header cat "$work/p_head"
# A spinning body's table adds r_equatorial,r_polar at the end; its summary adds the figure.
"$ICGEN" profile --mass 0.01 --mass-unit earth --layer granite --spin-period 12 -o "$work/ps.csv" \
  --summary "$work/ps.json" 2>/dev/null
head -1 "$work/ps.csv" > "$work/ps_head"
check profile_spin_header cat "$work/ps_head"
"${PYTHON:-python3}" -c "import json,sys; print(' '.join(json.load(open(sys.argv[1])).keys()))" \
  "$work/ps.json" > "$work/ps_keys"
check profile_spin_summary_keys cat "$work/ps_keys"
"$ICGEN" sod --dimension 1 --particles 100 -o "$work/s.h5" 2>/dev/null
"$ANALYZE" clumps "$work/s.h5" > "$work/c.tsv" 2>/dev/null
head -1 "$work/c.tsv" > "$work/c_head"
check clumps_header cat "$work/c_head"
exit $status
