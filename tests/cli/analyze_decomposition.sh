#!/usr/bin/env bash
# analyze decomposition (issue 22): the decomposition of a snapshot for P virtual ranks. One
# rank has no halo; no rank holds more than the cap (1.5x the mean particles) and the cost is
# balanced within 10% up to 4 ranks; a body cut in P pieces has halos, and each rank's gravity
# tree (its locally essential tree) holds its share and less than the whole; JSON has the same rows;
# bad input names the option.
set -euo pipefail
: "${ICGEN:?}" "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cd "$work"
"$ICGEN" body --mass 0.107 --mass-unit earth --layer iron:0.3 --layer granite --particles 3000 \
  -o body.h5 2>/dev/null
"$ANALYZE" decomposition body.h5 --ranks 1,2,3,4,16 > one.tsv 2> err.txt || fail "$(cat err.txt)"
"$ANALYZE" decomposition body.h5 --ranks 1,2,3,4,16 --format json > one.json || fail json
"$PYTHON" - one.tsv one.json <<'PY'
import sys, json
lines = [l.rstrip("\n").split("\t") for l in open(sys.argv[1]) if not l.startswith("#")]
head, rows = lines[0], [dict(zip(lines[0], r)) for r in lines[1:]]
assert head[:4] == ["ranks", "particles_max", "particles_max_over_mean", "cost_max_over_mean"], head
assert [int(r["ranks"]) for r in rows] == [1, 2, 3, 4, 16]
one = rows[0]
assert int(one["particles_max"]) == 3000 or abs(int(one["particles_max"]) - 3000) < 60, one
assert float(one["halo_max"]) == 0 and float(one["halo_mb_max"]) == 0, one
for r in rows[1:]:
    assert float(r["particles_max_over_mean"]) <= 1.5, r
    assert float(r["cost_max_over_mean"]) <= 1.1 or int(r["ranks"]) == 16, r
    assert int(r["halo_max"]) > 0, r  # one body cut in P pieces has halos
    # A rank's gravity tree holds its share and less than the whole.
    assert int(r["particles_max"]) <= int(r["let_particles_max"]) < 3000, r
assert int(one["let_particles_max"]) == 3000, one
j = json.load(open(sys.argv[2]))
assert [r["ranks"] for r in j["rows"]] == [1, 2, 3, 4, 16], j
assert j["rows"][3]["halo_max"] == int(rows[3]["halo_max"]), (j["rows"][3], rows[3])
PY
for bad in "--ranks 0" "--ranks two" "--bucket 0" "--reach 0.5" "--cost bogus" "--opening-angle 0"; do
  status=0
  "$ANALYZE" decomposition body.h5 $bad > /dev/null 2> err.txt || status=$?
  [ "$status" -eq 2 ] || fail "'$bad' exited $status"
  grep -q -- "${bad%% *}" err.txt || fail "'$bad': message does not name the option: $(cat err.txt)"
done
status=0
"$ANALYZE" decomposition missing.h5 > /dev/null 2> err.txt || status=$?
[ "$status" -eq 1 ] && grep -q "missing.h5" err.txt || fail "missing file: $status $(cat err.txt)"
echo "analyze decomposition: virtual ranks balanced within the cap, halos where bodies are cut"
