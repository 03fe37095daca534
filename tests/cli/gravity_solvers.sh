#!/usr/bin/env bash
# The gravity solvers from the command line (issue 26): a scene picks the tree or the fmm and
# sphrun names the solver at start; the fmm's run of a small planet conserves momentum to
# round-off (its forces are antisymmetric; the tree's are not, so its drift is larger), and each
# solver's own opening keys on the other solver are refused with a message naming the scene
# file, the key and its value (they would otherwise be silently ignored).
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$ICGEN" body --mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite --particles 2000 \
  -o body.h5 2>/dev/null
scene() {  # scene NAME [KEY = VALUE lines of [self_gravity]...]
  local name=$1; shift
  { printf '[run]\nt_end = 200.0\ncheckpoint_every = 0\nsnapshot_every = 200.0\n'
    printf '[hydro]\n[artificial_viscosity]\n[self_gravity]\n'
    for line in "$@"; do printf '%s\n' "$line"; done; } > "$name.toml"
}
scene fmm 'mode = "fmm"' 'expansion_order = 4' 'opening_angle = 0.6'
"$SPHRUN" fmm.toml --ic body.h5 --out fmm 2> fmm.txt || { cat fmm.txt; exit 1; }
grep -qF "gravity solver: fmm, order 4, opening angle 0.6, leaf cells of 64" fmm.txt ||
  { echo "FAIL: no solver line: $(cat fmm.txt)"; exit 1; }
scene tree 'mode = "tree"'
"$SPHRUN" tree.toml --ic body.h5 --out tree 2> tree.txt || { cat tree.txt; exit 1; }
grep -qF "gravity solver: tree, opening angle 0.5" tree.txt ||
  { echo "FAIL: no solver line: $(cat tree.txt)"; exit 1; }
momentum() { sed -n 's/.*conservation: .*momentum \([0-9.e+-]*\), angular.*/\1/p' "$1"; }
m_fmm=$(momentum fmm.txt) m_tree=$(momentum tree.txt)
awk -v f="$m_fmm" -v t="$m_tree" 'BEGIN { exit !(f < 1e-12 && f < t) }' ||
  { echo "FAIL: momentum drift fmm $m_fmm (bound 1e-12), tree $m_tree"; exit 1; }
refused() {  # refused SCENE PART... : sphrun exits non-zero naming every PART
  local name=$1; shift
  set +e
  "$SPHRUN" "$name.toml" --ic body.h5 --out "out_$name" 2> "$name.txt"
  local rc=$?
  set -e
  [ "$rc" -eq 1 ] || { echo "FAIL: $name exited $rc: $(cat "$name.txt")"; exit 1; }
  for part in "$@"; do
    grep -qF -- "$part" "$name.txt" || { echo "FAIL: $name lacks '$part': $(cat "$name.txt")"; exit 1; }
  done
}
scene fmm_relative 'mode = "fmm"' 'relative_criterion = 0.001'
refused fmm_relative "fmm_relative.toml" "relative_criterion = 0.001" "the fmm takes accuracy"
scene tree_accuracy 'mode = "tree"' 'accuracy = 0.001'
refused tree_accuracy "tree_accuracy.toml" "accuracy = 0.001" "the tree takes relative_criterion"
scene fmm_theta 'mode = "fmm"' 'opening_angle = 1.2'
refused fmm_theta "fmm_theta.toml" "opening_angle = 1.2" "must be below 1"
scene fmm_order 'mode = "fmm"' 'expansion_order = 9'
refused fmm_order "fmm_order.toml" "expansion_order" "9"
echo "gravity solvers: fmm momentum $m_fmm, tree $m_tree; refusals named"
