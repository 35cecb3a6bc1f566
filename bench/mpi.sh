#!/bin/bash
# make bench: the MPI sweep (build/rflex-mpi) on 1 rank and on 2, the same
# four GR-1 C2 flights of 5,000 steps as the forked sweep's benchmark
# (bench_solve writes build/bench/imbalance.study and its deck). Prints both
# wall times, the speed-up, and how many cases the machine really ran at once
# with 2 ranks: the processor time of mpirun and all its descendants (the
# ranks wait for their cases' processes, so theirs is counted) over the wall
# time. Both sweeps' rows must be the same but for wall_time.
set -u
if [ ! -x build/rflex-mpi ] || ! command -v mpirun >/dev/null; then
    echo "MPI sweep: skipped (no OpenMPI build: make mpi builds build/rflex-mpi)"
    exit 0
fi
study=build/bench/imbalance.study
if [ ! -f "$study" ]; then
    echo "MPI sweep: skipped ($study is written by build/bench/bench_solve)"
    exit 0
fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
TIMEFORMAT='%R %U %S'
declare -A wall cpu
for n in 1 2; do
    out=build/bench/mpi-np$n
    rm -rf "$out"
    mkdir -p "$out"
    t=$({ time mpirun -np $n --oversubscribe build/rflex-mpi sweep --out "$out" "$study" \
        > "$out/log" 2>&1; } 2>&1)
    if [ "$(grep -c ',yes,' "$out/imbalance.sweep.csv" 2>/dev/null)" != 4 ]; then
        echo "MPI sweep on $n rank(s) FAILED:"
        tail -5 "$out/log"
        exit 1
    fi
    read -r r u s <<< "$t"
    wall[$n]=$r
    cpu[$n]=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
done
rows() { sed 's/,[^,]*$//' "$1" | sort -t, -k1,1n; }
same=$(cmp -s <(rows build/bench/mpi-np1/imbalance.sweep.csv) \
    <(rows build/bench/mpi-np2/imbalance.sweep.csv) && echo "the same rows" || echo "ROWS DIFFER")
awk -v t1="${wall[1]}" -v t2="${wall[2]}" -v c2="${cpu[2]}" -v same="$same" 'BEGIN {
    printf "rflex-mpi sweep, 4 GR-1 C2 flights of 5,000 steps: %.3f s on 1 rank, %.3f s on 2: " \
        "speed-up %.2f; the machine ran %.2f cases at once with 2 ranks; %s\n",
        t1, t2, t1 / t2, c2 / t2, same }'
