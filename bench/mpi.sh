#!/bin/bash
# make bench: the MPI sweep (build/rflex-mpi) on 1 rank and on 2, the same
# four GR-1 C2 flights of 5,000 steps as the forked sweep's benchmark
# (bench_solve writes build/bench/imbalance.study and its deck). Prints both
# wall times, the speed-up, and how many cases the machine really ran at once
# with 2 ranks: the processor time of mpirun and all its descendants (the
# ranks wait for their cases' processes, so theirs is counted) over the wall
# time; best of 2 runs each. Also mpirun's own cost: a sweep on 2 ranks with
# every case already done. Both sweeps' rows must be the same but for
# wall_time.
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
# run N OUT: the sweep on N ranks into OUT; "wall cpu" (cpu: user + system
# of mpirun and its descendants)
run() {
    rm -rf "$2"
    mkdir -p "$2"
    t=$({ time mpirun -np "$1" --oversubscribe build/rflex-mpi sweep --out "$2" "$study" \
        > "$2/log" 2>&1; } 2>&1)
    if [ "$(grep -c ',yes,' "$2/imbalance.sweep.csv" 2>/dev/null)" != 4 ]; then
        echo "MPI sweep on $1 rank(s) FAILED:" >&2
        tail -5 "$2/log" >&2
        return 1
    fi
    read -r r u s <<< "$t"
    awk -v r="$r" -v u="$u" -v s="$s" 'BEGIN { print r, u + s }'
}
# the best of 2 runs of each (the machine is shared)
for n in 1 2; do
    for rep in 1 2; do
        out=build/bench/mpi-np$n
        [ $rep = 2 ] && out=$out-2
        t=$(run $n $out) || exit 1
        read -r r c <<< "$t"
        if [ -z "${wall[$n]:-}" ] || awk -v a="$r" -v b="${wall[$n]}" 'BEGIN { exit !(a < b) }'; then
            wall[$n]=$r
            cpu[$n]=$c
        fi
    done
done
# mpirun's own cost: the same sweep again on 2 ranks, every case already done
t0=$(date +%s.%N)
mpirun -np 2 --oversubscribe build/rflex-mpi sweep --out build/bench/mpi-np2 "$study" > /dev/null 2>&1
t1=$(date +%s.%N)
rows() { sed 's/,[^,]*$//' "$1" | sort -t, -k1,1n; }
same=$(cmp -s <(rows build/bench/mpi-np1/imbalance.sweep.csv) \
    <(rows build/bench/mpi-np2/imbalance.sweep.csv) && echo "the same rows" || echo "ROWS DIFFER")
awk -v t1="${wall[1]}" -v t2="${wall[2]}" -v c2="${cpu[2]}" -v su="$t0" -v sd="$t1" -v same="$same" 'BEGIN {
    printf "rflex-mpi sweep, 4 GR-1 C2 flights of 5,000 steps (best of 2): %.3f s on 1 rank, " \
        "%.3f s on 2: speed-up %.2f; the machine ran %.2f cases at once with 2 ranks; " \
        "mpirun start-up and shut-down %.3f s (the sweep again, every case done); %s\n",
        t1, t2, t1 / t2, c2 / t2, sd - su, same }'
