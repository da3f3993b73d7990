#!/usr/bin/env bash
# Poisson solve time on 128x64x64 (walls in y), channel (x, z periodic) and inflow/outflow
# (x Neumann-Dirichlet) on 1 rank, channel on 2 ranks, and the Helmholtz solve of the
# wall-normal velocity (implicit diffusion) on 1 rank. Needs FSI_BIN (set by ./fsi bench).
set -euo pipefail
bin="${FSI_BIN:?set FSI_BIN to the build bin directory}/fluid_poisson_bench"
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpirun --oversubscribe -np 1 "$bin" 128 64 64 30 "" channel
mpirun --oversubscribe -np 1 "$bin" 128 64 64 30 _inout inout
mpirun --oversubscribe -np 2 "$bin" 128 64 64 30 _2ranks channel
mpirun --oversubscribe -np 1 "$bin" 128 64 64 30 "" helmholtz_v
