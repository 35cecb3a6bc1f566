#!/bin/sh
# make check-mpi: the MPI sweep (build/rflex-mpi under mpirun) against the
# forked sweep (build/rflex -j 2) on one study of the test rocket, six cases,
# two of which do not converge (EI scaled to 0). Row by row, sorted by case,
# every column but wall_time must be the same text: the same cases and the
# same numbers to the last digit. With 2 ranks (both must have run cases:
# the distribution is dynamic) and with 1 (the master runs them all); a
# resumed MPI sweep (file cut after two rows and half a third); the cases
# that did not finish reported with the same reasons; a case whose process
# is killed reported as a row while the others run; another study's results
# file refused; -j refused under MPI.
set -u
if ! command -v mpirun >/dev/null || [ ! -x build/rflex-mpi ]; then
    echo "check-mpi: skipped: OpenMPI or build/rflex-mpi missing (make mpi builds it)"
    exit 0
fi
dir=build/check-mpi
rm -rf "$dir"
mkdir -p "$dir/fork" "$dir/np2" "$dir/np1" "$dir/res" "$dir/other"
# mpirun refuses root without these; containers may show fewer slots than ranks
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi() { n=$1; shift; mpirun -np "$n" --oversubscribe build/rflex-mpi "$@"; }

cat > "$dir/study.txt" <<EOF
# the test rocket: beam stiffness (0: the tangent is singular) against imbalance mass
deck ../../tests/rocket.bdf
param ei PBEAM * I1,I2 scale 0.0 1.0 1.5
param m  RKIMBAL 2 MASS value 0.02 0.05
EOF

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok   $1"; }
bad() { fail=$((fail + 1)); echo "FAIL $1"; }
# the rows of a results file without wall_time (the last column), by case
rows() { sed 's/,[^,]*$//' "$1" | { read -r h; echo "$h"; sort -t, -k1,1n; }; }
# the cases that did not finish, with their reasons, from a sweep's messages
why() { grep 'did not finish' "$1" | sed 's/ in [0-9.]* s//; s/ (rank [0-9]*)//' | sort; }

build/rflex sweep -j 2 --out "$dir/fork" "$dir/study.txt" > "$dir/fork.out" 2> "$dir/fork.err" ||
    bad "the forked sweep ran (exit $?)"
rows "$dir/fork/study.sweep.csv" > "$dir/fork.rows"
[ "$(wc -l < "$dir/fork.rows")" -eq 7 ] && [ "$(grep -c ',no$' "$dir/fork.rows")" -eq 2 ] &&
    ok "the forked sweep: 6 rows, 2 cases that did not converge" || bad "the forked sweep's rows"

for n in 2 1; do
    if mpi $n sweep --out "$dir/np$n" "$dir/study.txt" > "$dir/np$n.out" 2> "$dir/np$n.err"; then
        ok "mpirun -np $n: exit 0"
    else
        bad "mpirun -np $n: exit $? ($(tail -3 "$dir/np$n.err"))"
    fi
    rows "$dir/np$n/study.sweep.csv" > "$dir/np$n.rows"
    if cmp -s "$dir/fork.rows" "$dir/np$n.rows"; then
        ok "mpirun -np $n: the rows are the forked sweep's, digit for digit"
    else
        bad "mpirun -np $n: the rows differ from the forked sweep's:"
        diff "$dir/fork.rows" "$dir/np$n.rows"
    fi
    why "$dir/fork.err" > "$dir/fork.why"
    why "$dir/np$n.err" > "$dir/np$n.why"
    [ -s "$dir/np$n.why" ] && cmp -s "$dir/fork.why" "$dir/np$n.why" &&
        ok "mpirun -np $n: the cases that did not finish, reported as the forked sweep reports them" ||
        bad "mpirun -np $n: the reports of the cases that did not finish differ"
    grep -q "^6 case(s) run, 0 already done" "$dir/np$n.out" && ok "mpirun -np $n: 6 cases run" ||
        bad "mpirun -np $n: the summary: $(cat "$dir/np$n.out")"
done
grep -q '(rank 0)' "$dir/np2.err" && grep -q '(rank 1)' "$dir/np2.err" &&
    ok "mpirun -np 2: both ranks ran cases" || bad "mpirun -np 2: one rank ran every case"

# resume: the header, two rows and half of the third
csv="$dir/res/study.sweep.csv"
head -3 "$dir/np2/study.sweep.csv" > "$csv"
sed -n 4p "$dir/np2/study.sweep.csv" | cut -c1-20 | tr -d '\n' >> "$csv"
mpi 2 sweep --out "$dir/res" "$dir/study.txt" > "$dir/res.out" 2> "$dir/res.err" ||
    bad "resume: exit $?"
grep -q "^4 case(s) run, 2 already done" "$dir/res.out" &&
    ok "resume: the 2 cases in the file kept, the other 4 run" ||
    bad "resume: the summary: $(cat "$dir/res.out")"
rows "$csv" > "$dir/res.rows"
cmp -s "$dir/fork.rows" "$dir/res.rows" && ok "resume: the rows are the forked sweep's" ||
    { bad "resume: the rows differ:"; diff "$dir/fork.rows" "$dir/res.rows"; }

# another study's results are refused, not overwritten
echo "case,other" > "$dir/other/study.sweep.csv"
mpi 2 sweep --out "$dir/other" "$dir/study.txt" > /dev/null 2> "$dir/other.err"
st=$?
[ $st -eq 1 ] && grep -q "another study's" "$dir/other.err" &&
    [ "$(cat "$dir/other/study.sweep.csv")" = "case,other" ] &&
    ok "another study's results file: refused, exit 1, left as it was" ||
    bad "another study's results file: exit $st, $(cat "$dir/other.err")"

# a case whose process crashes is a row and the sweep goes on: the test
# rocket flown in 40,000 steps (about a second a case), the first case
# process seen (a child of a rank, itself a child of mpirun) killed by SIGSEGV
mkdir -p "$dir/crash"
sed 's/^TSTEPNL,1,200,1.e-3,10/TSTEPNL,1,40000,5.e-6,10/' tests/rocket.bdf > "$dir/crash/long.bdf"
printf 'deck long.bdf\nparam m RKIMBAL 2 MASS value 0.01 0.02 0.03\n' > "$dir/crash/crash.txt"
mpirun -np 2 --oversubscribe build/rflex-mpi sweep --out "$dir/crash" "$dir/crash/crash.txt" \
    > "$dir/crash.out" 2> "$dir/crash.err" &
mp=$!
killed=
i=0
while [ -z "$killed" ] && [ $i -lt 400 ] && kill -0 $mp 2> /dev/null; do
    for r in $(pgrep -P $mp); do
        c=$(pgrep -P "$r" | head -1)
        if [ -n "$c" ] && [ -z "$killed" ]; then kill -SEGV "$c" && killed=$c; fi
    done
    sleep 0.05
    i=$((i + 1))
done
wait $mp
st=$?
if [ -z "$killed" ]; then
    bad "crash: no case process was seen to kill"
elif [ $st -eq 0 ] && grep -q "ended abnormally (signal 11)" "$dir/crash.err" &&
    [ "$(grep -c ',no,' "$dir/crash/crash.sweep.csv")" -eq 1 ] &&
    [ "$(grep -c ',yes,' "$dir/crash/crash.sweep.csv")" -eq 2 ]; then
    ok "crash: the killed case is a row (converged no, signal 11), the other 2 ran"
else
    bad "crash: exit $st, $(grep 'case ' "$dir/crash.err")"
fi

build/rflex-mpi sweep -j 2 "$dir/study.txt" > /dev/null 2>&1
st=$?
[ $st -eq 2 ] && ok "rflex-mpi sweep -j: refused (exit 2)" || bad "rflex-mpi sweep -j: exit $st"

echo "check-mpi: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
