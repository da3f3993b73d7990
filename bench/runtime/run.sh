#!/usr/bin/env bash
# Runtime benchmark (issue 2): coupling-window round trip (control + data) for 1, 1e3, 1e5
# interface points with 1 coupler rank and 1 / 2 participant ranks, and the CPU share of waiting
# processes (target <= 1 %). Needs FSI_BIN (set by ./fsi bench) or a bench_runtime on PATH.
set -euo pipefail
bin="${FSI_BIN:+$FSI_BIN/}bench_runtime"
export OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
dir=$(mktemp -d /tmp/fsi-bench-runtime-XXXXXX)
trap 'rm -rf "$dir"' EXIT
for ranks in 1 2; do
  FSI_ENDPOINT="ipc://$dir/control.sock" FSI_RUN_TOKEN="bench-$$" \
    mpirun --oversubscribe -x FSI_ENDPOINT -x FSI_RUN_TOKEN \
    -np 1 "$bin" coupler : -np "$ranks" "$bin" participant 2>/dev/null
done
