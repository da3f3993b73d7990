#!/bin/sh
# Solid benchmark (issue 4): 41^3 block, m = 3, fracture on; contact on (as scenes run: the
# headline) and off; 1 and 2 ranks (contact on). Prints `name: value unit` lines:
# solid_bonds_per_s (wall clock, contact on), solid_bonds_per_s_cpu, solid_bonds_per_s_no_contact,
# solid_speedup_2ranks (wall), solid_bytes_per_bond (plus the 2-rank rates).
# Usage: bench/solid/run.sh [BUILD_DIR]   (default build/release; `./fsi bench solid` sets FSI_BIN)
set -e
BUILD=${1:-build/release}
BIN=${FSI_BIN:-$BUILD/bin}/bench_solid
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
STEPS=${STEPS:-40}
one=$(mpirun --oversubscribe -np 1 "$BIN" --steps "$STEPS" --contact 1)
onenc=$(mpirun --oversubscribe -np 1 "$BIN" --steps "$STEPS" --contact 0)
two=$(mpirun --oversubscribe -np 2 "$BIN" --steps "$STEPS" --contact 1)
fig() { sed -n "s/^$1: \([^ ]*\).*/\1/p"; }
echo "$one" | grep -E '^solid_(bonds_per_s|bonds_per_s_cpu|bytes_per_bond|step_wall_time|step_cpu_time):'
echo "$onenc" | grep -E '^solid_bonds_per_s_no_contact(_cpu)?:'
r1=$(echo "$one" | fig solid_bonds_per_s)
r2=$(echo "$two" | fig solid_bonds_per_s)
c1=$(echo "$one" | fig solid_bonds_per_s_cpu)
c2=$(echo "$two" | fig solid_bonds_per_s_cpu)
echo "solid_bonds_per_s_2ranks: $r2 bonds/s"
echo "solid_bonds_per_s_2ranks_cpu: $c2 bonds/s"
python3 -c "print('solid_speedup_2ranks: %.3f x' % ($r2 / $r1))"
python3 -c "print('solid_speedup_2ranks_cpu: %.3f x' % ($c2 / $c1))"
k1=$(echo "$one" | fig solid_kernel_bonds_per_s_cpu)
k2=$(echo "$two" | fig solid_kernel_bonds_per_s_cpu)
python3 -c "print('solid_kernel_speedup_2ranks_cpu: %.3f x' % ($k2 / $k1))"
