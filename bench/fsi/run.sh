#!/usr/bin/env bash
# Immersed-boundary forcing and normal-probe cost per marker (issue 7) on the seed grid with a
# block of 336 spheres (~43k markers): 1 and 2 ranks. Needs FSI_BIN (set by ./fsi bench).
# REPEATS (default 7, at least 5) timed repeats; the load average is printed with the figures.
set -euo pipefail
bin="${FSI_BIN:?set FSI_BIN to the build bin directory}/bench_fsi"
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() { mpirun --oversubscribe --mca mpi_yield_when_idle 1 -np "$1" "$bin" "${REPEATS:-7}"; }
awk '{printf "fsi_bench_loadavg_1min: %s load\n", $1}' /proc/loadavg
run 1
run 2 | grep -v -e '^fsi_ibm_markers' -e '^fsi_ibm_iterations' -e '^fsi_ibm_repeats'
awk '{printf "fsi_bench_loadavg_1min_after: %s load\n", $1}' /proc/loadavg
