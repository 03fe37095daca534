#!/usr/bin/env bash
# Record a build's outputs on every sample (at its default size) and on the verification
# scenes, or compare two records: the guard that a refactoring changes no result.
#   scripts/record-compare.sh record BUILD_DIR RECORD_DIR [CASE...]
#   scripts/record-compare.sh compare REFERENCE_DIR RECORD_DIR [--rtol R] [--skip-parameters]
# A record holds, per case, every HDF5 file the case wrote (snapshots, ICs, bodies) and its
# text tables (diagnostics.tsv, remnants.tsv, ...). `compare` reads them with h5py and says,
# per case and file, "identical" (every dataset and attribute bit for bit, the columns of the
# tables that are not wall-clock figures the same text) or the largest relative difference of
# any dataset (|a - b| / max|a| over the dataset); it exits 1 if any difference exceeds
# --rtol (default 0: bit for bit); --skip-parameters leaves the scene's text record in
# /Parameters out. Wall-clock columns (wall time, updates/s, seconds by phase)
# and lines of timing are never compared.
# Cases (all by default): sod sedov relax-planet giant-impact disruption qd-scan comet-on-ice
# sod3d noh evrard impact60k (the 60k-particle two-body impact of bench/whole-step for 50 s).
# Programs and samples run from BUILD_DIR with this checkout's sample scripts (a record of
# another build uses the same scripts, so only the programs differ). RECORD_SET="k=v ..."
# adds --set k=v to sphrun in the verification scenes (sod3d noh evrard impact60k), e.g. to
# hold an input fixed across a change in how it is read.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
all_cases="sod sedov relax-planet giant-impact disruption qd-scan comet-on-ice sod3d noh evrard impact60k"

usage() { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 2; }
[ $# -ge 3 ] || usage
mode=$1; shift

if [ "$mode" = compare ]; then
  exec /usr/bin/python3 "$here/record-compare.d/compare.py" "$@"
fi
[ "$mode" = record ] || usage
build=$(cd "$1" && pwd); record=$2; shift 2
cases=${*:-$all_cases}
mkdir -p "$record"; record=$(cd "$record" && pwd)
export BUILD_DIR=$build
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
ICGEN=$build/icgen/icgen SPHRUN=$build/sphrun/sphrun ANALYZE=$build/analyze/analyze
d=$here/record-compare.d
extra=()
for kv in ${RECORD_SET:-}; do extra+=(--set "$kv"); done

run_case() {
  local name=$1 out=$record/$1
  rm -rf "$out"; mkdir -p "$out"
  case $name in
    sod) OUT=$out bash "$root/samples/sod/run.sh" ;;
    sedov) OUT=$out bash "$root/samples/sedov/run.sh" ;;
    relax-planet) OUT=$out bash "$root/samples/relax-planet/run.sh" ;;
    giant-impact) OUT=$out bash "$root/samples/giant-impact/run.sh" ;;
    disruption) OUT=$out bash "$root/samples/planetesimal-disruption/run.sh" ;;
    qd-scan) OUT=$out bash "$root/samples/planetesimal-disruption/scan.sh" ;;
    comet-on-ice) OUT=$out bash "$root/samples/comet-on-ice/run.sh" ;;
    sod3d)
      # 9 n^3 with n = 12 (the box's 0.5 sides need H < 0.25: 576 particles are too few).
      "$ICGEN" sod --dimension 3 --particles 15552 --gamma 1.6666666666666667 -o "$out/ic.h5"
      "$SPHRUN" "$root/samples/sod/scene3d.toml" --ic "$out/ic.h5" --out "$out/run" --quiet "${extra[@]}" ;;
    noh)
      "$ICGEN" noh --particles 8000 -o "$out/ic.h5"
      "$SPHRUN" "$d/noh.toml" --ic "$out/ic.h5" --out "$out/run" --quiet "${extra[@]}" ;;
    evrard)
      "$ICGEN" evrard --particles 4000 -o "$out/ic.h5"
      "$SPHRUN" "$d/evrard.toml" --ic "$out/ic.h5" --out "$out/run" --quiet "${extra[@]}" ;;
    impact60k)
      local body=(--mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite --particles 30000)
      "$ICGEN" body "${body[@]}" --seed 1 -o "$out/target.h5" 2>/dev/null
      "$ICGEN" body "${body[@]}" --seed 2 -o "$out/impactor.h5" 2>/dev/null
      "$ICGEN" impact --target "$out/target.h5" --impactor "$out/impactor.h5" --speed 1.2 \
        --speed-unit vesc --angle 45 -o "$out/ic.h5" 2>/dev/null
      "$SPHRUN" "$root/samples/giant-impact/scene.toml" --ic "$out/ic.h5" --out "$out/run" \
        --set run.t_end=50 --set run.snapshot_every=25 --set run.checkpoint_every=0 --quiet \
        "${extra[@]}" ;;
    *) echo "record-compare: unknown case '$name' (cases: $all_cases)" >&2; exit 2 ;;
  esac
}

for c in $cases; do
  start=$(date +%s)
  # A subshell outside any if/&&/|| keeps set -e in force inside run_case.
  set +e
  (set -e; run_case "$c") > "$record/$c.log" 2>&1
  rc=$?
  set -e
  if [ $rc -ne 0 ]; then
    echo "record-compare: $c FAILED (see $record/$c.log)" >&2; exit 1
  fi
  echo "record-compare: $c recorded in $(( $(date +%s) - start )) s"
  # Keep the outputs that carry results; drop pictures and ParaView files (derived, large).
  find "$record/$c" -type f \( -name '*.png' -o -name '*.vtu' -o -name '*.pvd' \) -delete
done
