#!/usr/bin/env bash
# Fluid solver time per cell per RK3 step on 128x64x64 at Re_b = 10 (issue 3 targets: periodic
# channel <= 250 ns on 1 rank, >= 1.8x on 2 ranks, implicit >= 15x less wall time per simulated
# second than explicit). Needs FSI_BIN (set by ./fsi bench). STEPS (default 10) timed steps.
set -euo pipefail
bin="${FSI_BIN:?set FSI_BIN to the build bin directory}/bench_fluid"
steps="${STEPS:-10}"
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# yield_when_idle: a rank waiting in MPI gives its core away (the machine is shared).
run() { mpirun --oversubscribe --mca mpi_yield_when_idle 1 -np "$1" "$bin" "$2" "$steps"; }
fig() { awk -v k="$1" '$1 == k":" {print $2}'; }
ch=$(run 1 channel); echo "$ch"
io=$(run 1 inout); echo "$io"
chi=$(run 1 channel_implicit); echo "$chi"
ioi=$(run 1 inout_implicit); echo "$ioi"
tg=$(run 1 tgv64); echo "$tg"
ch2=$(run 2 channel); echo "$ch2"
awk -v a="$(echo "$ch" | fig fluid_channel_wall_per_sim_second)" \
    -v b="$(echo "$chi" | fig fluid_channel_implicit_wall_per_sim_second)" \
    'BEGIN {printf "fluid_channel_implicit_speedup_per_sim_time: %.2f x\n", a / b}'
awk -v a="$(echo "$io" | fig fluid_inout_wall_per_sim_second)" \
    -v b="$(echo "$ioi" | fig fluid_inout_implicit_wall_per_sim_second)" \
    'BEGIN {printf "fluid_inout_implicit_speedup_per_sim_time: %.2f x\n", a / b}'
awk -v a="$(echo "$ch" | fig fluid_channel_ns_per_cell_step)" \
    -v b="$(echo "$ch2" | fig fluid_channel_ns_per_cell_step_2ranks)" \
    'BEGIN {printf "fluid_channel_speedup_2ranks: %.2f x\n", a / b}'
