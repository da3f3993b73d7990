#!/bin/sh
# Solid benchmark (issue 4): 41^3 block, m = 3, fracture on; contact off/on; 1 and 2 ranks.
# Prints `name: value unit` lines: solid_bonds_per_s, solid_bonds_per_s_contact,
# solid_speedup_2ranks, solid_bytes_per_bond (plus the 2-rank rates).
# Usage: bench/solid/run.sh [BUILD_DIR]   (default build/release; `./fsi bench solid` sets FSI_BIN)
# Rates are timed by CPU time (see bench_solid.cpp): the machine may be shared.
set -e
BUILD=${1:-build/release}
BIN=${FSI_BIN:-$BUILD/bin}/bench_solid
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
STEPS=${STEPS:-40}
one=$(mpirun --oversubscribe -np 1 "$BIN" --steps "$STEPS" --contact 0)
onec=$(mpirun --oversubscribe -np 1 "$BIN" --steps "$STEPS" --contact 1)
two=$(mpirun --oversubscribe -np 2 "$BIN" --steps "$STEPS" --contact 0)
r1=$(echo "$one" | sed -n 's/^solid_bonds_per_s: \([^ ]*\).*/\1/p')
r2=$(echo "$two" | sed -n 's/^solid_bonds_per_s: \([^ ]*\).*/\1/p')
echo "$one" | grep -E '^solid_(bonds_per_s|bytes_per_bond):'
echo "$onec" | grep -E '^solid_bonds_per_s_contact:'
echo "solid_bonds_per_s_2ranks: $r2 bonds/s"
python3 -c "print('solid_speedup_2ranks: %.3f x' % ($r2 / $r1))"
k1=$(echo "$one" | sed -n 's/^solid_kernel_bonds_per_s: \([^ ]*\).*/\1/p')
k2=$(echo "$two" | sed -n 's/^solid_kernel_bonds_per_s: \([^ ]*\).*/\1/p')
python3 -c "print('solid_kernel_speedup_2ranks: %.3f x' % ($k2 / $k1))"
