#!/usr/bin/env bash
# Runs `rstep ARGS... --out DIR` once as one process and once under mpirun with 3 ranks
# (oversubscribed on one machine), and fails unless both write the same files, bit for bit.
# Usage: mpi_equality.sh RSTEP MPIEXEC WORKDIR ARGS...
set -euo pipefail
rstep=$1 mpiexec=$2 work=$3
shift 3
rm -rf "$work"
mkdir -p "$work"
# OpenMPI refuses to start as root without these; its own allocations are not ours to check.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0"
"$rstep" "$@" --out "$work/one"
"$mpiexec" --oversubscribe -np 3 "$rstep" "$@" --out "$work/three"
diff -r "$work/one" "$work/three"
files=$(find "$work/one" -type f | wc -l)
echo "mpi_equality: $files files identical (1 process, 3 ranks)"
rm -rf "$work"
