#!/usr/bin/env bash
# Giant impact, the main job: two differentiated Mars-mass bodies (iron core 30%, granite
# mantle), each built on stretched-equal-area shells and relaxed by `icgen body --relax`,
# collided at 45 degrees and 1.2 mutual escape speeds by `icgen impact`, run by sphrun
# (hydro, artificial viscosity, self-gravity; scene.toml beside this script), then:
#   $OUT/remnants.tsv   bound remnants of the last snapshot (analyze remnants)
#   $OUT/disk.tsv       planet, disk and escaping matter about the largest (analyze disk)
#   $OUT/run.pvd        the run as a ParaView time series (analyze vtk)
#   $OUT/impact.png     the last snapshot's surface density (SPH projection along z)
#   $OUT/impact_slice.png  its density in the orbit plane (cross-section z = 0)
#   $OUT/impact.mp4     every snapshot on one view and colour range
# Knobs (environment):
#   PARTICLES (5000)     per body
#   RELAX_TIME (5)       settling time per body, dynamical times
#   T_END (14400)        simulated seconds (4 h: contact at ~3100 s, then the graze, the
#                        separation or re-impact)
#   SPEED (1.2) ANGLE (45)  at contact: mutual escape speeds, degrees
#   OUT (./giant_impact_out)
#   RESUME (0)           1: keep the bodies and the set-up already in OUT (target.h5, ic.h5)
#                        and continue the run from its last checkpoint (written every
#                        600 s of wall time; a 1e6-particle run takes hours), instead of
#                        starting again; the knobs that made them (OUT/setup.txt) must be
#                        unchanged, T_END aside
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source "$here/../find_programs.sh"
PARTICLES=${PARTICLES:-5000}
RELAX_TIME=${RELAX_TIME:-5}
T_END=${T_END:-14400}
SPEED=${SPEED:-1.2}
ANGLE=${ANGLE:-45}
OUT=${OUT:-$PWD/giant_impact_out}
RESUME=${RESUME:-0}
mkdir -p "$OUT"
start=$SECONDS
keep() { [ "$RESUME" = 1 ] && [ -s "$1" ] && echo "giant-impact: resuming: keeping $1" >&2; }
# The knobs that the kept bodies and set-up were made with: a resume with others would
# silently continue the old run under the new names.
setup="PARTICLES=$PARTICLES RELAX_TIME=$RELAX_TIME SPEED=$SPEED ANGLE=$ANGLE"
if [ "$RESUME" = 1 ] && { [ -s "$OUT/target.h5" ] || [ -s "$OUT/ic.h5" ]; }; then
  kept=$(cat "$OUT/setup.txt" 2>/dev/null) ||
    { echo "giant-impact: RESUME=1: $OUT/setup.txt is missing, so the knobs that made" \
        "the kept bodies are unknown; run without RESUME=1 to build them again" >&2; exit 1; }
  for knob in $setup; do
    case " $kept " in *" $knob "*) ;; *)
      echo "giant-impact: RESUME=1: $OUT was made with '$kept'; ${knob%%=*} is now" \
        "${knob#*=}. Give the same knobs, or run without RESUME=1 to start again" >&2; exit 1 ;;
    esac
  done
fi
# A fresh build forgets the old knobs first and records the new ones once the set-up is
# complete, so that an interrupted build leaves no record that a resume could trust.
[ "$RESUME" = 1 ] || rm -f "$OUT/setup.txt"
body=(--mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite
      --particles "$PARTICLES" --relax --relax-time "$RELAX_TIME" --quiet)
keep "$OUT/target.h5" || "$ICGEN" body "${body[@]}" --seed 1 -o "$OUT/target.h5"
keep "$OUT/ic.h5" ||
  "$ICGEN" body "${body[@]}" --seed 2 -o - |
  "$ICGEN" impact --target "$OUT/target.h5" --impactor - --speed "$SPEED" --speed-unit vesc \
    --angle "$ANGLE" -o "$OUT/ic.h5"
echo "$setup" > "$OUT/setup.txt.tmp" && mv "$OUT/setup.txt.tmp" "$OUT/setup.txt"
echo "giant-impact: bodies and impact set-up in $((SECONDS - start)) s" >&2
if keep "$OUT/run/checkpoint.h5"; then
  "$SPHRUN" "$here/scene.toml" --resume "$OUT/run" --set "run.t_end=$T_END"
else
  "$SPHRUN" "$here/scene.toml" --ic "$OUT/ic.h5" --out "$OUT/run" --overwrite --set "run.t_end=$T_END"
fi
last=$(ls "$OUT"/run/snapshot_*.h5 | sort | tail -n 1)
"$ANALYZE" remnants "$last" | tee "$OUT/remnants.tsv"
"$ANALYZE" disk "$last" > "$OUT/disk.tsv"
"$ANALYZE" vtk "$OUT/run" -o "$OUT/run.pvd"
"$ANALYZE" image "$last" -o "$OUT/impact.png"
"$ANALYZE" image "$last" --slice z=0 -o "$OUT/impact_slice.png"
"$ANALYZE" movie "$OUT/run" -o "$OUT/impact.mp4" --pixels 600
echo "giant-impact: done in $((SECONDS - start)) s; open $OUT/run.pvd in ParaView," \
  "pictures $OUT/impact.png, $OUT/impact_slice.png and $OUT/impact.mp4, remnants in $OUT/remnants.tsv, disk in $OUT/disk.tsv" >&2
