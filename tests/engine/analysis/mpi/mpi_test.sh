#!/bin/sh
# `mpirun -np 3 blockrun sweep` writes the results.csv of a one-process `blockrun sweep --jobs 1`,
# byte for byte (docs/diagram-format.md#7-sweeps-many-runs-of-one-diagram). Usage: mpi_test.sh BLOCKRUN MPIRUN SWEEP SCRATCH
set -e
blockrun=$1 mpirun=$2 sweep=$3 scratch=$4
rm -rf "$scratch"
mkdir -p "$scratch"
# CI runs as root, which Open MPI refuses unless told; 3 processes on a 2-core machine oversubscribe.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$blockrun" sweep "$sweep" --out "$scratch/one" --jobs 1 --quiet
timeout 240 "$mpirun" -np 3 --oversubscribe "$blockrun" sweep "$sweep" --out "$scratch/mpi" --jobs 1
cmp "$scratch/one/results.csv" "$scratch/mpi/results.csv"
echo "cases per process (timings.csv's worker is <process>.<thread>):"
tail -n +2 "$scratch/mpi/timings.csv" | cut -d, -f3 | cut -d. -f1 | sort | uniq -c
echo "results.csv identical: $(wc -l < "$scratch/one/results.csv") lines"
