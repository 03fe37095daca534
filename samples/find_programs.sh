# Sourced by the sample scripts: find icgen, sphrun and analyze on PATH, or else in the build
# folder (${BUILD_DIR:-build} of the repository; override with BUILD_DIR).
sample_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$sample_root/build}
for program in icgen sphrun analyze; do
  if command -v "$program" >/dev/null 2>&1; then
    declare "${program^^}=$(command -v "$program")"
  elif [ -x "$BUILD_DIR/$program/$program" ]; then
    declare "${program^^}=$BUILD_DIR/$program/$program"
  else
    echo "samples: cannot find $program on PATH or in $BUILD_DIR (build first, or set BUILD_DIR)" >&2
    exit 1
  fi
done
export ICGEN SPHRUN ANALYZE
