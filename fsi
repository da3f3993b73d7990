#!/usr/bin/env bash
# poroFSI launcher: setup | build | run | demo | test | bench | docs.  `./fsi help` for usage.
set -eEuo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
BUILD="${FSI_BUILD_DIR:-$ROOT/build/release}"
JOBS="${FSI_JOBS:-$(nproc)}"
PACKAGES=(build-essential cmake pkg-config libopenmpi-dev openmpi-bin libzmq3-dev cppzmq-dev
  libprotobuf-dev protobuf-compiler libeigen3-dev libfftw3-dev libhdf5-openmpi-dev libgtest-dev
  libtomlplusplus-dev python3 python3-matplotlib python3-h5py python3-numpy)

# Open MPI on loopback only, oversubscription allowed, root allowed (DESIGN.md §7).
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader,tcp

usage() {
  cat <<USAGE
usage: ./fsi COMMAND [ARGS]
  setup                 install the Debian packages poroFSI needs (idempotent)
  build [--debug]       configure and build (build/release or build/debug)
  run SCENE [--out DIR] [--set key=value]... [--launch mpmd|separate] [--restart DIR] [--force]
                        validate SCENE, then run it (prints the mpirun commands it runs)
  demo                  the default demo scene end to end, with its plot (out/demo)
  test [CTEST ARGS]     the default test suite (everything not labelled slow)
  test --all            every test, slow ones included
  bench [NAME] [--record]  benchmarks (runtime, fluid, solid, ...); --record appends to bench/RESULTS.md
  docs                  regenerate docs/config-reference.md from the schemas
USAGE
}

die() { echo "fsi: $*" >&2; exit 1; }
# Any other failing command still ends the launcher with a one-line reason.
trap 'rc=$?; echo "fsi: \`${BASH_COMMAND}\` failed with status $rc" >&2; exit $rc' ERR

cmd_setup() {
  local missing=() installed
  # dpkg-query exits 1 when any named package is unknown or absent; that is the normal case on a
  # fresh machine, so its status is not an error here (its output still lists what is installed).
  installed=$(dpkg-query -W -f='${Package} ${Status}\n' "${PACKAGES[@]}" 2>/dev/null | awk '/ok installed/ {print $1}' || true)
  for p in "${PACKAGES[@]}"; do
    grep -qx "$p" <<<"$installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "fsi setup: installing ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || die "setup: not root and no sudo; install as root: apt-get install ${missing[*]}"
    sudo="sudo"
  fi
  $sudo apt-get update -qq || die "setup: 'apt-get update' failed (status $?); check the network or the apt sources"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    || die "setup: 'apt-get install' failed (status $?) for: ${missing[*]}"
}

cmd_build() {
  local type=Release
  if [ "${1:-}" = "--debug" ]; then type=Debug; BUILD="$ROOT/build/debug"; fi
  cmd_setup
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=$type >/dev/null
  fi
  cmake --build "$BUILD" -j "$JOBS"
}

ensure_built() { cmd_build; }

cmd_run() {
  ensure_built
  exec /usr/bin/python3 "$ROOT/tools/fsi_run.py" --bin "$BUILD/bin" "$@"
}

cmd_demo() {
  ensure_built
  local out="$ROOT/out/demo"
  /usr/bin/python3 "$ROOT/tools/fsi_run.py" --bin "$BUILD/bin" "$ROOT/configs/porous_channel.toml" --out "$out" --force
  /usr/bin/python3 "$ROOT/tools/porous_plots.py" "$out"
  echo "demo: plots written to $out (porosity_permeability.png, stress_pdf.png, midplane.png)"
}

cmd_test() {
  ensure_built
  local args=(-LE slow)
  if [ "${1:-}" = "--all" ]; then args=(); shift; fi
  cd "$BUILD"
  ctest --output-on-failure --timeout 600 -j 2 "${args[@]}" "$@"
}

cmd_bench() {
  ensure_built
  /usr/bin/python3 "$ROOT/tools/fsi_bench.py" --root "$ROOT" --bin "$BUILD/bin" "$@"
}

cmd_docs() {
  ensure_built
  "$BUILD/bin/fsi-config-doc" > "$ROOT/docs/config-reference.md.tmp"
  mv "$ROOT/docs/config-reference.md.tmp" "$ROOT/docs/config-reference.md"
  echo "wrote docs/config-reference.md"
}

c="${1:-help}"; shift || true
case "$c" in
  setup) cmd_setup "$@" ;;
  build) cmd_build "$@" ;;
  run) cmd_run "$@" ;;
  demo) cmd_demo "$@" ;;
  test) cmd_test "$@" ;;
  bench) cmd_bench "$@" ;;
  docs) cmd_docs "$@" ;;
  help|-h|--help) usage ;;
  *) echo "fsi: unknown command '$c'" >&2; usage >&2; exit 2 ;;
esac
