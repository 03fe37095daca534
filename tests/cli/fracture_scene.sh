#!/usr/bin/env bash
# [fracture] from the command line (issue 21): `icgen body --flaws` seeds Weibull flaws
# (NumFlaws, FirstFlawIndices, ActivationThresholds; the seed recorded), `icgen impact` keeps
# both bodies' flaws, sphrun draws flaws for initial conditions without them; a 10 km basalt
# body at rest under its own gravity with strength and fracture stays undamaged (max D < 1e-3,
# the issue's bound) for 10 sound-crossing times; `analyze vtk` exports the damage.
set -euo pipefail
: "${ICGEN:?}" "${SPHRUN:?}" "${ANALYZE:?}" "${PYTHON:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$ICGEN" body --radius 10 --layer basalt --particles 1000 --flaws --flaw-seed 11 -o body.h5 \
  2> body.txt || { cat body.txt; exit 1; }
grep -qF "flaws (seed 11" body.txt || { echo "FAIL: no flaw line: $(cat body.txt)"; exit 1; }
"$PYTHON" - <<'PY'
import h5py, numpy as np
with h5py.File("body.h5") as f:
    p = f["PartType0"]
    n = p["Coordinates"].shape[0]
    count = p["NumFlaws"][:].ravel()
    first = p["FirstFlawIndices"][:].ravel()
    eps = p["ActivationThresholds"][:].ravel()
    # BA95: N ln N flaws plus one per particle left bare (fracture_flaws.cpp: 9.1 N at 9000).
    assert count.min() >= 1, "a particle without flaws"
    assert np.ceil(n * np.log(n)) <= count.sum() <= np.ceil(n * np.log(n)) + 20, count.sum()
    assert eps.size == count.sum()
    for i in range(n):
        e = eps[first[i]:first[i] + count[i]]
        assert (np.diff(e) > 0).all(), f"particle {i}: thresholds not ascending"
    par = dict(f["Parameters"].attrs)
    assert par["body:flaw_seed"] in (b"11", "11"), par.get("body:flaw_seed")
PY
# Both bodies' flaws in an impact set-up, each particle still pointing at its own.
"$ICGEN" body --radius 3 --layer basalt --particles 200 --flaws --flaw-seed 2 -o small.h5 2>/dev/null
"$ICGEN" impact --target body.h5 --impactor small.h5 --speed 100 --angle 0 -o impact.h5 2>/dev/null
"$PYTHON" - <<'PY'
import h5py, numpy as np
with h5py.File("body.h5") as a, h5py.File("small.h5") as b, h5py.File("impact.h5") as c:
    def by_id(f):
        p = f["PartType0"]
        ids, cnt, first = p["ParticleIDs"][:].ravel(), p["NumFlaws"][:].ravel(), p["FirstFlawIndices"][:].ravel()
        eps = p["ActivationThresholds"][:].ravel()
        return ids, [tuple(eps[first[i]:first[i] + cnt[i]]) for i in range(len(ids))]
    ids_c, flaws_c = by_id(c)
    ids_a, flaws_a = by_id(a)
    ids_b, flaws_b = by_id(b)
    assert len(ids_c) == len(ids_a) + len(ids_b)
    got = sorted(flaws_c)
    want = sorted(flaws_a + flaws_b)
    assert got == want, "the impact file lost or mixed flaws"
PY
cat > rest.toml <<'TOML'
[run]
t_end = 44.0
snapshot_every = 11.0
checkpoint_every = 0
[hydro]
density_estimate = "continuity"
[artificial_viscosity]
[self_gravity]
[strength]
[fracture]
TOML
"$SPHRUN" rest.toml --ic body.h5 --out rest 2> rest.txt || { cat rest.txt; exit 1; }
grep -qF "fracture" rest.txt || { echo "FAIL: effects line lacks fracture: $(cat rest.txt)"; exit 1; }
if grep -qF "drew" rest.txt; then echo "FAIL: flaws drawn although the IC has them"; exit 1; fi
# Measured: D = 0 throughout; the largest tensile strain reaches 0.21 of its particle's
# weakest flaw (printed as the margin).
"$PYTHON" - <<'PY'
import glob, h5py, numpy as np
worst, margin = 0, 0
for name in sorted(glob.glob("rest/snapshot_*.h5")):
    with h5py.File(name) as f:
        p = f["PartType0"]
        worst = max(worst, p["Damages"][:].max())
        assert "NumActiveFlaws" in p and "ActivationThresholds" in p
        P, S, rho, c = p["Pressures"][:], p["DeviatoricStresses"][:], p["Densities"][:], p["SoundSpeeds"][:]
        first, eps = p["FirstFlawIndices"][:].ravel(), p["ActivationThresholds"][:].ravel()
        K = rho * c**2
        E = 9 * K * 22.7e9 / (3 * K + 22.7e9)  # basalt's G (Benz & Asphaug 1999)
        sig = np.zeros((len(P), 3, 3))
        for a, (r, q) in enumerate([(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)]):
            sig[:, r, q] = S[:, a]
            sig[:, q, r] = S[:, a]
        sig -= P[:, None, None] * np.eye(3)
        strain = np.linalg.eigvalsh(sig)[:, -1] / E
        margin = max(margin, (strain / eps[first]).max())
print(f"body at rest: max damage {worst:.3g}; largest strain / weakest flaw {margin:.3g}")
assert worst < 1e-3, f"a body at rest broke: max D = {worst}"
PY
mkdir vtk
"$ANALYZE" vtk rest -o vtk/run.pvd 2>/dev/null
grep -qa 'Name="Damages"' vtk/run_0001.vtu || { echo "FAIL: vtk lacks Damages"; exit 1; }
# Initial conditions without flaws: drawn at run start from [fracture] seed, the same each time.
"$ICGEN" body --radius 10 --layer basalt --particles 300 -o plain.h5 2>/dev/null
for k in 1 2; do
  "$SPHRUN" rest.toml --ic plain.h5 --out drawn$k --set run.t_end=1.0 --set run.snapshot_every=1.0 \
    --set fracture.seed=9 2> drawn$k.txt || { cat drawn$k.txt; exit 1; }
  grep -qF "drew" drawn$k.txt || { echo "FAIL: no flaws drawn: $(cat drawn$k.txt)"; exit 1; }
done
"$PYTHON" - <<'PY'
import h5py, numpy as np
a = h5py.File("drawn1/snapshot_0000.h5")["PartType0/ActivationThresholds"][:]
b = h5py.File("drawn2/snapshot_0000.h5")["PartType0/ActivationThresholds"][:]
assert a.size > 0 and np.array_equal(a, b), "one seed, two flaw sets"
PY
echo "fracture_scene: ok"
