# Sourced by the cli tests of sphrun's run folders and resumes: a fresh working folder ($work,
# removed on exit) holding a 200-particle 1D Sod IC (ic.h5) and a scene (scene.toml) that
# snapshots every 0.005 s and checkpoints every 0.01 s; `fail` and `expect_error TEXT CMD...`
# (CMD must exit 1 with TEXT in its message). Needs ICGEN.
: "${ICGEN:?}"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
expect_error() {
  local text=$1; shift
  set +e; "$@" > /dev/null 2> err.txt; local rc=$?; set -e
  [ "$rc" -eq 1 ] || fail "$* exited $rc, expected 1: $(cat err.txt)"
  grep -q -- "$text" err.txt || fail "$*: message lacks '$text': $(cat err.txt)"
}
"$ICGEN" sod --dimension 1 --particles 200 -o ic.h5 2> /dev/null
cat > scene.toml <<TOML
[run]
t_end = ${SOD1D_T_END:-0.02}
snapshot_every = 0.005
dimension = 1
checkpoint_every = 0.01
[box]
periodic = [2.0, 0, 0]
[hydro]
kernel = "cubic_spline"
eta = 1.2348
[artificial_viscosity]
[materials.0]
gamma = 1.4
TOML
