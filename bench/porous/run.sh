#!/usr/bin/env bash
# Work-precision of the porous-channel demo (issue 10): the demo's variants (explicit diffusion,
# grids 48/64/96/128, the seed's material with the dynamic or the quasi-static elastic solid) run
# one after another; their wall and CPU time, time per window in each phase, the solid's share
# and their outputs (rigid-phase permeability, σ_f at 0.997 before and after fracture, broken
# bonds, mean damage) as figures (bench/porous/work_precision.py). One repeat takes ~7 min on
# the idle 2-core machine. Needs FSI_BIN and FSI_ROOT (set by ./fsi bench); WP_ONLY="label ..."
# runs a subset; WP_KEEP=DIR keeps the run directories there (for tools/plot_work_precision.py).
set -euo pipefail
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
awk '{printf "wp_loadavg_1min: %s load\n", $1}' /proc/loadavg
if [ -n "${WP_KEEP:-}" ]; then work="$WP_KEEP"; keep=--keep; else work=$(mktemp -d); keep=; trap 'rm -rf "$work"' EXIT; fi
# shellcheck disable=SC2086
/usr/bin/python3 "$(dirname "$0")/work_precision.py" "${FSI_ROOT:?}" "${FSI_BIN:?}" "$work" $keep ${WP_ONLY:+--only $WP_ONLY}
